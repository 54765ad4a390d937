// The glTF files of the MakeHuman samples (samples/makehuman_arm/README.md "The rig", "The examples"):
// rig.glb, the skinned rest body, and one example file per pose, the rig's node hierarchy with the
// pose's local rotations and the example shape as an unskinned mesh on the mesh node. Both the
// one-arm sample and the whole-body sample write their files through these, so the two share one layout.
#pragma once
#include <torqueskin/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "synth/makehuman_rig.h"
#include "util/gltf_builder.h"

namespace tsk::synth::makehuman {

// The node hierarchy shared by the rig and the examples: node 0 the mesh node (a root with identity
// transform, `kMeshName`), node 1 + i bone i with the rest translation and `local_rotations[i]`.
// `generator` is asset.generator; `extras` (when not null) asset.extras.
ojson base_document(const Rig& rig, bool skinned, const std::vector<Quat>& local_rotations, const ojson& extras,
                    const std::string& generator);

// rig.glb: the rest body with normals, skin weights (JOINTS_0/1, WEIGHTS_0/1), inverse bind matrices
// (the inverses of `rest_world`) and the skin `game_engine`.
void write_rig_glb(const std::filesystem::path& file, const Rig& rig, const BodyMesh& body, const SkinWeights& sw,
                   const std::vector<Mat4>& rest_world, const std::string& generator);

// One example: the bones at `local_rotations`, mesh node `body` holding `positions` (world space,
// glTF vertex order of the rig) with the rig's indices, no normals; `extras` describes the pose.
void write_example_glb(const std::filesystem::path& file, const Rig& rig, const BodyMesh& body, const std::vector<Quat>& local_rotations,
                       const std::vector<Vec3>& positions, const ojson& extras, const std::string& generator);

}  // namespace tsk::synth::makehuman
