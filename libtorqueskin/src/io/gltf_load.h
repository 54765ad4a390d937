// Loading a glTF 2.0 asset (.gltf with external or embedded buffers, or .glb), Draco-compressed
// primitives decoded (KHR_draco_mesh_compression, bitstreams 2.1 and 2.2). Images are not decoded.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "skeleton/gltf_read.h"  // what is read out of a loaded model

namespace tinygltf {
class Model;
}

namespace tsk {

// Loads `path` into `model`. Throws tsk::Error naming the file and tinygltf's reason. Warnings from
// the parser are appended to `warnings` (may be null).
void load_gltf(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings = nullptr);
// The same, also giving the asset's JSON text: what tinygltf drops (KHR_animation_pointer channels,
// which have no target.node) is read from it.
void load_gltf_with_json(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings, std::string& json_text);

// Loads an asset from its bytes (GLB when they start with the magic "glTF", else JSON). `name` is
// used in messages. External buffer URIs are joined to `base_dir` and read through `read_file` when
// it is given (the joined path, lexically normalised), else from disk. Same settings and repairs as load_gltf.
void load_gltf_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir, tinygltf::Model& model,
                           std::vector<std::string>* warnings = nullptr,
                           const std::function<std::string(const std::string&)>* read_file = nullptr, std::string* json_text = nullptr);

// Fixes what tinygltf 2.7 gets wrong after decoding KHR_draco_mesh_compression (strides, failed
// decodes, shared views; see the .cpp). load_gltf calls it; loaders from memory must call it too.
void repair_draco_decoding(tinygltf::Model& model, const std::string& path);

}  // namespace tsk
