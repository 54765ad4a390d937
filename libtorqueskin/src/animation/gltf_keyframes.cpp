#include "animation/gltf_keyframes.h"

#include <torqueskin/model.h>
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include "io/accessor.h"

namespace tsk {

bool GltfKeyframes::describe(int64_t index, KeyframeAccessor& out) const {
  if (index < 0 || index >= static_cast<int64_t>(model_.accessors.size())) return false;
  const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
  out.component_type = a.componentType;
  out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  if (out.components < 0) out.components = 0;
  out.normalized = a.normalized;
  out.count = a.count;
  out.has_view = a.bufferView >= 0;
  out.sparse_count = a.sparse.isSparse && a.sparse.count > 0 ? static_cast<uint64_t>(a.sparse.count) : 0;
  return true;
}

bool GltfKeyframes::read(int64_t index, const std::string& where, std::vector<double>& out) const {
  out = read_accessor_as_double(model_, static_cast<int>(index), file_ + ": " + where + " (/accessors/" + std::to_string(index) + ")");
  return true;
}

std::vector<Clip> read_asset_clips(const tinygltf::Model& model, const std::string& json_text, const std::string& file,
                                   const TorqueModel& torque_model) {
  if (model.animations.empty() && json_text.find("\"animations\"") == std::string::npos) return {};
  const nlohmann::json root = nlohmann::json::parse(json_text, nullptr, false);
  if (root.is_discarded()) throw Error(file + ": its JSON could not be read a second time for its animations");
  ClipModelTarget target;
  target.node = torque_model.mesh_node;
  if (target.node >= 0 && target.node < static_cast<int>(model.nodes.size()))
    target.mesh = model.nodes[static_cast<size_t>(target.node)].mesh;
  target.several_channels = torque_model.several_channels();
  if (target.several_channels)
    for (const TorqueChannel& c : torque_model.channels) target.ranges.emplace_back(c.min, c.max);
  else
    target.ranges.emplace_back(torque_model.torque_min, torque_model.torque_max);
  GltfKeyframes data(model, file);
  ThrowingSink sink(file);
  return read_clips(root, target, data, sink);
}

}  // namespace tsk
