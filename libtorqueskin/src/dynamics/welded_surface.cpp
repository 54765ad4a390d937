// The fitted asset's welded rest surface as the mass computation reads it: the model's rest shape
// (the mesh skinned at rest, world space) and triangles, each welded vertex weighted like the glTF
// vertex that drives it (its representative).
#include <torqueskin/dynamics.h>
#include <torqueskin/skeleton.h>

namespace tsk {

SkinnedSurface welded_rest_surface(const FittedAsset& asset) {
  const TorqueModel& model = asset.model;
  const MeshGeometry& g = asset.geometry;
  SkinnedSurface s;
  s.segment_count = g.joints.size();
  for (const int node : g.joints) s.segment_names.push_back(asset.skeleton.label(node));
  const size_t n = model.welded_count();
  s.positions.resize(n);
  s.influence_offset.assign(1, 0);
  for (size_t v = 0; v < n; ++v) {
    s.positions[v] = Vec3(model.rest_positions[3 * v], model.rest_positions[3 * v + 1], model.rest_positions[3 * v + 2]);
    const uint32_t r = model.representative[v];
    for (uint32_t i = g.influence_offset[r]; i < g.influence_offset[r + 1]; ++i) {
      s.influence_segment.push_back(g.influence_joint[i]);
      s.influence_weight.push_back(g.influence_weight[i]);
    }
    s.influence_offset.push_back(static_cast<uint32_t>(s.influence_segment.size()));
  }
  s.triangles = model.triangles;
  return s;
}

}  // namespace tsk
