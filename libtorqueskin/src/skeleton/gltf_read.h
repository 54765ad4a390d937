// Reading the node hierarchy and mesh geometry out of a loaded tinygltf model (private: the public
// headers never name tinygltf). load_gltf (io/gltf_load.h) gives the model.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

// Builds the hierarchy; throws tsk::Error (naming `file`) on cycles or a node with two parents.
Skeleton read_skeleton(const tinygltf::Model& model, const std::string& file);

// Local transform of a glTF node (matrix, or T·R·S).
Mat4 node_local_matrix(const tinygltf::Model& model, int node);

// Reads the mesh of `node`. `file` is used in messages. Throws tsk::Error with the JSON pointer of
// what is wrong (missing POSITION, index out of range, a skinned vertex with no weight, ...).
MeshGeometry read_mesh_geometry(const tinygltf::Model& model, int node, const std::string& file);

// The mesh nodes of an asset that have a skin (node indices, ascending).
std::vector<int> skinned_mesh_nodes(const tinygltf::Model& model);

}  // namespace tsk
