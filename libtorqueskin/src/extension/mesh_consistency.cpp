#include "extension/mesh_consistency.h"

#include <algorithm>
#include <cmath>

#include "extension/extension_reader.h"

namespace tsk {

namespace {

double bounding_diagonal(const std::vector<Vec3>& points) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return points.empty() ? 0.0 : (hi - lo).norm();
}

// Welded vertices share a bind position: a reordered or edited mesh breaks this first.
bool weld_matches_positions(const TorqueModel& m, const MeshGeometry& g, const std::string& pointer, IssueSink& sink) {
  const double diag = bounding_diagonal(g.positions);
  for (size_t v = 0; v < m.weld_map.size(); ++v) {
    const uint32_t r = m.representative[m.weld_map[v]];
    const double d = (g.positions[v] - g.positions[r]).norm();
    if (d > kWeldTolerance * diag) {
      sink.add("TSK_WELD_POSITION_MISMATCH", pointer + "/surface/weldMap",
               "glTF vertex " + std::to_string(v) + " is welded to vertex " + std::to_string(m.weld_map[v]) + " but lies " +
                   std::to_string(d) + " from its representative (glTF vertex " + std::to_string(r) +
                   "); the mesh was edited (or its vertices reordered) after fitting.");
      return false;
    }
  }
  return true;
}

bool rest_positions_match(const TorqueModel& m, const MeshGeometry& g, const Skeleton& sk, const std::string& pointer, IssueSink& sink) {
  const size_t welded = m.welded_count();
  std::vector<Vec3> rest(welded), bind(welded), lbs(welded);
  for (size_t v = 0; v < welded; ++v) {
    rest[v] = Vec3(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
    bind[v] = g.positions[m.representative[v]];
  }
  std::vector<Mat4> world, joints;
  compute_world(sk, sk.rest_local, world);
  joint_matrices(g, world, joints);
  linear_blend_skin(g, joints.data(), bind.data(), m.representative.data(), welded, lbs.data());
  const double diag = std::max(bounding_diagonal(rest), 1e-30);
  for (size_t v = 0; v < welded; ++v) {
    const double deviation = (lbs[v] - rest[v]).norm() / diag;
    if (!(deviation <= kRestPositionsTolerance)) {
      sink.add("TSK_REST_POSITIONS_MISMATCH", pointer + "/surface/restPositions",
               "Welded vertex " + std::to_string(v) + " lies " + std::to_string(deviation) +
                   " of the bounding-box diagonal from the mesh skinned at the rest pose; the rig or its rest pose changed after fitting.");
      return false;
    }
  }
  return true;
}

}  // namespace

void check_triangles_against_mesh(const TorqueModel& m, const MeshGeometry& g, const std::string& pointer, IssueSink& sink) {
  size_t k = 0;
  for (size_t t = 0; t < g.triangles.size(); ++t) {
    const Triangle& tri = g.triangles[t];
    if (tri[0] >= m.weld_map.size() || tri[1] >= m.weld_map.size() || tri[2] >= m.weld_map.size()) break;  // the reader's to report
    const Triangle welded{m.weld_map[tri[0]], m.weld_map[tri[1]], m.weld_map[tri[2]]};
    if (welded[0] == welded[1] || welded[1] == welded[2] || welded[0] == welded[2]) continue;  // collapsed by the weld
    // A cyclic rotation is the same triangle with the same winding: meshopt's TRIANGLES codec
    // (EXT_meshopt_compression) rotates triangles, and nothing reads the glTF corners' order.
    const Triangle r1{welded[1], welded[2], welded[0]}, r2{welded[2], welded[0], welded[1]};
    if (k >= m.triangles.size() || (m.triangles[k] != welded && m.triangles[k] != r1 && m.triangles[k] != r2)) {
      sink.add("TSK_TRIANGLES_MISMATCH", pointer + "/surface/triangles",
               "glTF triangle " + std::to_string(t) + " of the mesh, welded, is not the extension's triangle " + std::to_string(k) +
                   "; the mesh's indices were edited after fitting.");
      return;
    }
    ++k;
  }
  if (k != m.triangles.size())
    sink.add("TSK_TRIANGLES_MISMATCH", pointer + "/surface/triangles",
             "The mesh has " + std::to_string(k) + " triangles (welded, collapsed ones dropped), the extension " +
                 std::to_string(m.triangles.size()) + "; the mesh's indices were edited after fitting.");
}

void check_extension_against_mesh(const TorqueModel& m, const MeshGeometry& g, const Skeleton& sk, const std::string& pointer,
                                  IssueSink& sink) {
  if (m.weld_map.size() != g.vertex_count()) {
    sink.add("TSK_ACCESSOR_COUNT_MISMATCH", pointer + "/surface/weldMap",
             "The weld map has " + std::to_string(m.weld_map.size()) + " entries for a mesh of " + std::to_string(g.vertex_count()) +
                 " vertices; the mesh was edited after fitting.");
    return;
  }
  if (!weld_matches_positions(m, g, pointer, sink)) return;
  check_triangles_against_mesh(m, g, pointer, sink);
  rest_positions_match(m, g, sk, pointer, sink);
}

}  // namespace tsk
