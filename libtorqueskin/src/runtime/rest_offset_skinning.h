// The rest formulation's last position step (docs/method.md §9, schemas/README.md step 8r): the solve
// gives rest-space positions p_v of the free vertices, and each is skinned as an offset from the rest
// shape, y_v = LBS_v(q) + K_v(q) (p_v − x̂_v) with K_v(q) = L_v(q) · L_v(rest)⁻¹ (model/vertex_skinning.h,
// the map the fit un-skinned the examples with). L_v(rest)⁻¹ is fixed by the rig, so it is computed
// once here; L_v(q) is the 3×3 part of the matrix that skins v's LBS position, which the skinning
// stream hands over (skin_stream.h linear_parts), so per frame only two mat-vecs remain.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/model.h>
#include <torqueskin/skeleton.h>

#include <vector>

namespace tsk {

class RestOffsetSkinning {
 public:
  // Solve row i is free vertex model.factor_perm[i]. Throws tsk::Error when a free vertex's skinning
  // matrix at the rest pose (the skeleton's rest_local) is singular (lint's smoke evaluation reports it).
  RestOffsetSkinning(const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton);

  // linear_parts: this frame's L_v(q) per free vertex (model.free_vertices order), 9 doubles row-major
  // each. rows: per solve row, the solved rest-space position p as a packed row (x, y, z, 0), replaced
  // by its posed position. y: the welded vertices' LBS positions as packed rows. Allocation-free.
  void apply(const double* linear_parts, const float* y, float* rows) const;

 private:
  std::vector<uint32_t> row_free_, row_vertex_;  // per solve row: its free vertex index, its welded vertex
  std::vector<Vec3> row_rest_;                   // x̂ per solve row (the stored float32 rest shape)
  std::vector<Mat3> rest_inverse_;               // L_v(rest)⁻¹ per solve row
};

// L_v(rest)⁻¹ of glTF vertex `source` under the skeleton's rest pose, with `rest_joint` the rest pose's
// skinning matrices; false when L_v(rest) is singular (skinning_invertible). Shared with lint and the GPU packer.
bool rest_skinning_inverse_of(const MeshGeometry& rig, const std::vector<Mat4>& rest_joint, uint32_t source, Mat3& inverse);

// The rest pose's skinning matrices world(joint) · inverse_bind.
std::vector<Mat4> rest_joint_matrices(const MeshGeometry& rig, const Skeleton& skeleton);

}  // namespace tsk
