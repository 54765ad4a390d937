#include "runtime/rest_offset_skinning.h"

#include <string>

#include "model/vertex_skinning.h"

namespace tsk {

std::vector<Mat4> rest_joint_matrices(const MeshGeometry& rig, const Skeleton& skeleton) {
  std::vector<Mat4> world, joint;
  compute_world(skeleton, skeleton.rest_local, world);
  joint_matrices(rig, world, joint);
  return joint;
}

bool rest_skinning_inverse_of(const MeshGeometry& rig, const std::vector<Mat4>& rest_joint, uint32_t source, Mat3& inverse) {
  const Mat3 l = skinning_linear_part(rig, rest_joint.data(), source);
  if (!skinning_invertible(l)) return false;
  inverse = l.inverse();
  return true;
}

RestOffsetSkinning::RestOffsetSkinning(const TorqueModel& m, const MeshGeometry& rig, const Skeleton& skeleton) {
  const std::vector<Mat4> rest_joint = rest_joint_matrices(rig, skeleton);
  for (uint32_t i = 0; i < m.factor_n; ++i) {
    const uint32_t f = m.factor_perm[i], w = m.free_vertices[f], source = m.representative[w];
    row_free_.push_back(f);
    row_vertex_.push_back(w);
    row_rest_.emplace_back(m.rest_positions[3 * w], m.rest_positions[3 * w + 1], m.rest_positions[3 * w + 2]);
    Mat3 inverse;
    if (!rest_skinning_inverse_of(rig, rest_joint, source, inverse))
      throw Error("glTF vertex " + std::to_string(source) +
                  " (free in the rest formulation) has a singular skinning matrix at the rest pose, so its solved offset cannot be " +
                  "skinned; fix its skin weights or inverse-bind matrices and fit again");
    rest_inverse_.push_back(inverse);
  }
}

void RestOffsetSkinning::apply(const double* linear_parts, const float* y, float* rows) const {
  for (size_t i = 0; i < row_vertex_.size(); ++i) {
    float* r = rows + 4 * i;
    const float* lbs = y + 4 * static_cast<size_t>(row_vertex_[i]);
    const Vec3 d = rest_inverse_[i] * (Vec3(r[0], r[1], r[2]) - row_rest_[i]);
    // K (p − x̂) as L(q) · (L(rest)⁻¹ (p − x̂)): two mat-vecs instead of a 3×3 product.
    const double* L = linear_parts + 9 * static_cast<size_t>(row_free_[i]);
    for (int c = 0; c < 3; ++c) r[c] = static_cast<float>(lbs[c] + (L[3 * c] * d[0] + L[3 * c + 1] * d[1] + L[3 * c + 2] * d[2]));
  }
}

}  // namespace tsk
