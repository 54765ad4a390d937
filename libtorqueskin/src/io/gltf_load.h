// Loading a glTF 2.0 asset (.gltf with external or embedded buffers, or .glb), Draco-compressed
// primitives decoded (KHR_draco_mesh_compression, bitstreams 2.1 and 2.2). Images are not decoded.
#pragma once
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

// Loads `path` into `model`. Throws tsk::Error naming the file and tinygltf's reason. Warnings from
// the parser are appended to `warnings` (may be null).
void load_gltf(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings = nullptr);

// Fixes what tinygltf 2.7 gets wrong after decoding KHR_draco_mesh_compression (strides, failed
// decodes, shared views; see the .cpp). load_gltf calls it; loaders from memory must call it too.
void repair_draco_decoding(tinygltf::Model& model, const std::string& path);

}  // namespace tsk
