// N_v of the normals step (schemas/README.md, Evaluation step 9): the bind-space normal of every glTF
// vertex that its LBS normal is skinned from. The mesh's NORMAL where it has one (authored hard edges
// and smoothing kept); otherwise the one-ring normal of the welded bind shape. Shared by the CPU
// evaluator and the GPU blob packer so both runtimes start from the same vectors.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/model.h>

#include <vector>

namespace tsk {

std::vector<Vec3> rest_normals(const TorqueModel& model, const MeshGeometry& rig);

}  // namespace tsk
