// The TSK_torque_skinning extension (schemas/README.md): the one writer of its JSON and accessors, and
// load's entry to the one reader of its rules (extension/extension_reader.h, which lint shares).
// Nothing else in torqueskin touches the extension's JSON.
#pragma once
#include <torqueskin/model.h>

#include <string>

#include "util/gltf_builder.h"

namespace tinygltf {
class Model;
}

namespace tsk {

inline constexpr const char* kExtensionName = "TSK_torque_skinning";

// Adds the model to the asset: accessors appended through `builder`, the extension object on
// nodes[model.mesh_node], the name in extensionsUsed (not extensionsRequired: the plain skin is the
// fallback). An extension object already on that node is replaced.
void write_tsk_extension(ojson& doc, GltfBuilder& builder, const TorqueModel& model);

// Reads the model of the node carrying the extension (the only one, or `node` when ≥ 0). Throws
// tsk::Error on the first rule broken, naming the file, the JSON pointer, what is wrong (the message
// `torqueskin lint` shows), its lint code and what to do.
TorqueModel read_tsk_extension(const tinygltf::Model& asset, const std::string& file, int node = -1);

// Nodes that carry the extension.
std::vector<int> nodes_with_tsk_extension(const tinygltf::Model& asset);

}  // namespace tsk
