// Per-vertex skinning matrices for the rest formulation (docs/method.md §9): the fit un-skins each
// example's offsets from LBS with them and the runtime skins the solved rest-space offsets back,
// so both use this one definition.
//
// L_v(q) is the linear (3×3) part of vertex v's skinning matrix Σ_j w_vj · J_j(q) (J_j = world_j ·
// inverse_bind_j, the weights those of the glTF vertex v). The offset map K_v(q) = L_v(q) · L_v(rest)⁻¹
// takes an offset from the rest shape to the posed one: K_v(rest) = I.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/types.h>

namespace tsk {

// L_v: the linear part of glTF vertex `vertex`'s skinning matrix for the joint matrices `joint_matrix`
// (one per skin joint). Allocation-free.
Mat3 skinning_linear_part(const MeshGeometry& geometry, const Mat4* joint_matrix, uint32_t vertex);

// K_v(q) = L_v(q) · rest_inverse, where rest_inverse = L_v(rest)⁻¹. Allocation-free.
inline Mat3 rest_offset_map(const MeshGeometry& geometry, const Mat4* joint_matrix, uint32_t vertex, const Mat3& rest_inverse) {
  return skinning_linear_part(geometry, joint_matrix, vertex) * rest_inverse;
}

// True when L is invertible well enough to un-skin through it (|det L| above 1e-12 of its scale³).
bool skinning_invertible(const Mat3& linear_part);

}  // namespace tsk
