#include "skeleton/morph_weights.h"

#include <nlohmann/json.hpp>

namespace tsk {

const std::vector<double>& instance_morph_weights(const std::vector<double>& node_weights, const std::vector<double>& mesh_weights) {
  return node_weights.empty() ? mesh_weights : node_weights;
}

std::vector<double> morph_weights_from_json(const nlohmann::json* weights) {
  std::vector<double> out;
  if (weights == nullptr || !weights->is_array()) return out;
  // tinygltf's reading, which the loader's geometry comes from: the numbers before the first non-number.
  for (const nlohmann::json& w : *weights) {
    if (!w.is_number()) break;
    out.push_back(w.get<double>());
  }
  return out;
}

}  // namespace tsk
