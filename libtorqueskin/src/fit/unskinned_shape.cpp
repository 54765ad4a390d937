#include "fit/unskinned_shape.h"

#include <string>

#include "model/vertex_skinning.h"

namespace tsk {

namespace {

std::vector<Mat4> joint_matrices_at(const ExampleSet& set, const std::vector<Mat4>& local) {
  std::vector<Mat4> world, jm;
  compute_world(set.skeleton, local, world);
  joint_matrices(set.rig, world, jm);
  return jm;
}

}  // namespace

std::vector<Mat3> rest_skinning_inverse(const ExampleSet& set) {
  const std::vector<Mat4> jm = joint_matrices_at(set, set.skeleton.rest_local);
  std::vector<Mat3> inverse(set.weld.size());
  for (size_t v = 0; v < inverse.size(); ++v) {
    const uint32_t g = set.weld.representative[v];
    const Mat3 l = skinning_linear_part(set.rig, jm.data(), g);
    if (!skinning_invertible(l))
      throw Error(set.manifest.rig + ": glTF vertex " + std::to_string(g) +
                  " has a singular skinning matrix at the rest pose (zero or degenerate inverse-bind matrices or weights), so the rest " +
                  "formulation cannot un-skin it; fix its skin or use --formulation lbs-relative");
    inverse[v] = l.inverse();
  }
  return inverse;
}

std::vector<Vec3> unskinned_shape(const ExampleSet& set, const Example& e, const std::vector<Vec3>& rest,
                                  const std::vector<Mat3>& rest_inverse) {
  const std::vector<Mat4> jm = joint_matrices_at(set, e.local);
  std::vector<Vec3> u(set.weld.size());
  for (size_t v = 0; v < u.size(); ++v) {
    const uint32_t g = set.weld.representative[v];
    const Mat3 k = rest_offset_map(set.rig, jm.data(), g, rest_inverse[v]);
    if (!skinning_invertible(k))
      throw Error(e.file + ": glTF vertex " + std::to_string(g) +
                  " has a singular skinning matrix at this example's pose, so the rest formulation cannot un-skin it; " +
                  "use --formulation lbs-relative");
    u[v] = rest[v] + k.inverse() * (e.shape[v] - e.lbs[v]);
  }
  return u;
}

}  // namespace tsk
