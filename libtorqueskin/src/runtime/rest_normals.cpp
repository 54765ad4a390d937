#include "runtime/rest_normals.h"

#include "mesh/normals.h"

namespace tsk {

std::vector<Vec3> rest_normals(const TorqueModel& m, const MeshGeometry& rig) {
  if (!rig.normals.empty()) return rig.normals;
  const size_t nw = m.welded_count();
  std::vector<Vec3> bind(nw), welded(nw);
  for (size_t w = 0; w < nw; ++w) bind[w] = rig.positions[m.representative[w]];
  vertex_normals(bind.data(), nw, m.triangles, welded.data());
  std::vector<Vec3> out(m.gltf_vertex_count);
  for (uint32_t v = 0; v < m.gltf_vertex_count; ++v) out[v] = welded[m.weld_map[v]];
  return out;
}

}  // namespace tsk
