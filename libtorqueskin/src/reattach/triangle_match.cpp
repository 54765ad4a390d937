#include "reattach/triangle_match.h"

#include <algorithm>
#include <map>

namespace tsk {

namespace {

Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace

std::vector<Triangle> welded_triangles(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& weld_map) {
  std::vector<Triangle> out;
  out.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    const Triangle w{weld_map[t[0]], weld_map[t[1]], weld_map[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    out.push_back(w);
  }
  return out;
}

TriangleMatch match_triangles(const std::vector<Triangle>& model, const std::vector<Triangle>& rewritten) {
  TriangleMatch out;
  // Model triangles by corner set, each list in index order; `next` consumes them.
  std::map<Triangle, std::vector<uint32_t>> by_corners;
  for (size_t t = 0; t < model.size(); ++t) by_corners[sorted(model[t])].push_back(static_cast<uint32_t>(t));
  std::map<Triangle, size_t> next;
  out.model_triangle.assign(rewritten.size(), TriangleMatch::kNone);
  size_t matched = 0;
  for (size_t t = 0; t < rewritten.size(); ++t) {
    const Triangle key = sorted(rewritten[t]);
    const auto it = by_corners.find(key);
    size_t& used = next[key];
    if (it == by_corners.end() || used >= it->second.size()) {
      ++out.unmatched_new;
      continue;
    }
    const uint32_t m = it->second[used++];
    out.model_triangle[t] = m;
    ++matched;
    if (m != t || model[m] != rewritten[t]) ++out.moved;
  }
  out.unmatched_model = model.size() - matched;
  return out;
}

}  // namespace tsk
