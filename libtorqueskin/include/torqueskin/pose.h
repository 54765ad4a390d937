// Poses in and posed meshes out.
//
// load_pose: a glTF file whose nodes give a pose (any asset with the rig's node names: an example,
// an animation frame exported as a scene) → the local transform of every node of `skeleton`
// (matched by node name; unnamed rigs by node index when the node counts agree). Every node of
// skeleton.skin_joints must be given: a file lacking some is refused naming them, unless the
// missing-joints policy is `rest` (they keep their rest transform, with a warning). Other nodes the
// file lacks keep their rest transform. Output: one Mat4 per skeleton node, as Evaluator::evaluate takes.
//
// write_posed_mesh: an evaluated frame → a static glTF: one mesh node named `node_name` with the
// primitives, vertex count and order of `geometry`, world-space POSITION and NORMAL, and its indices.
// `positions` and `normals`: 3 floats per glTF vertex of `geometry` (geometry.vertex_count() × 3).
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tsk {

// What a pose or example file lacking some skin joints means: refused (default), or those joints at rest.
enum class MissingJoints { refuse, rest };
// Process-wide, for every pose and example loader (the CLI: --missing-joints); thread-safe.
void set_missing_joints(MissingJoints policy);
MissingJoints missing_joints();

// Throws tsk::Error naming the file when it cannot be read or lacks skin joints. Node names the rig lacks are reported in
// `warnings` (may be null), as are the parser's warnings.
std::vector<Mat4> load_pose(const std::string& path, const Skeleton& skeleton, std::vector<std::string>* warnings);

// The same from a file's bytes; `name` is used in messages, `base_dir` resolves a .gltf's buffers.
std::vector<Mat4> load_pose_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                        const Skeleton& skeleton, std::vector<std::string>* warnings);

// .glb or .gltf (+ .bin) by the extension of `path`, written atomically. Throws tsk::Error naming the file.
void write_posed_mesh(const std::string& path, const MeshGeometry& geometry, const std::string& node_name,
                      const std::vector<float>& positions, const std::vector<float>& normals);

}  // namespace tsk
