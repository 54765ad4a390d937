#include "dynamics/surface_caps.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

namespace tsk::dynamics {

namespace {
using Edge = std::pair<uint32_t, uint32_t>;

// The loop's mean skin weights, merged over its vertices' influences (sorted by segment, so deterministic).
void append_mean_weights(SkinnedSurface& s, const std::vector<uint32_t>& loop) {
  std::map<uint16_t, double> sum;
  for (const uint32_t v : loop)
    for (uint32_t i = s.influence_offset[v]; i < s.influence_offset[v + 1]; ++i) sum[s.influence_segment[i]] += s.influence_weight[i];
  for (const auto& [segment, w] : sum) {
    s.influence_segment.push_back(segment);
    s.influence_weight.push_back(w / static_cast<double>(loop.size()));
  }
  s.influence_offset.push_back(static_cast<uint32_t>(s.influence_segment.size()));
}
}  // namespace

size_t cap_boundary_loops(SkinnedSurface& s, const std::string& what) {
  std::set<Edge> directed;
  for (const Triangle& t : s.triangles)
    for (int c = 0; c < 3; ++c) {
      const Edge e{t[c], t[(c + 1) % 3]};
      if (!directed.insert(e).second)
        throw Error(what + ": the edge between vertices " + std::to_string(e.first) + " and " + std::to_string(e.second) +
                    " is used twice in the same direction (triangles with opposite orientation, or more than two triangles on one "
                    "edge); its volume is undefined: fix the mesh's winding so that it encloses its limb");
    }
  // A boundary edge a→b has no b→a; the cap runs each such edge backwards, so the next boundary edge of
  // a loop starts where this one ends.
  std::map<uint32_t, uint32_t> next;
  for (const Edge& e : directed)
    if (!directed.count({e.second, e.first}) && !next.emplace(e.first, e.second).second)
      throw Error(what + ": vertex " + std::to_string(e.first) +
                  " starts two open boundary edges (two holes touch there); its volume is undefined: close or separate the holes");
  size_t loops = 0;
  while (!next.empty()) {
    std::vector<uint32_t> loop;
    uint32_t v = next.begin()->first;
    while (true) {
      const auto it = next.find(v);
      if (it == next.end()) break;
      loop.push_back(v);
      v = it->second;
      next.erase(it);
    }
    if (v != loop.front())
      throw Error(what + ": the open boundary through vertex " + std::to_string(loop.front()) +
                  " does not close into a loop; its volume is undefined: fix the mesh's boundary");
    Vec3 centroid = Vec3::Zero();
    for (const uint32_t u : loop) centroid += s.positions[u];
    centroid /= static_cast<double>(loop.size());
    const auto c = static_cast<uint32_t>(s.positions.size());
    s.positions.push_back(centroid);
    append_mean_weights(s, loop);
    for (size_t i = 0; i < loop.size(); ++i) s.triangles.push_back({loop[(i + 1) % loop.size()], loop[i], c});
    ++loops;
  }
  return loops;
}

}  // namespace tsk::dynamics
