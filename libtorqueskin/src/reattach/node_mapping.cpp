#include "reattach/node_mapping.h"

#include <algorithm>
#include <map>

namespace tsk {

namespace {

// Names that occur exactly once, with their node.
std::map<std::string, int> unique_names(const Skeleton& s) {
  std::map<std::string, int> first;
  std::map<std::string, int> count;
  for (size_t n = 0; n < s.size(); ++n) {
    if (s.name[n].empty()) continue;
    if (count[s.name[n]]++ == 0) first[s.name[n]] = static_cast<int>(n);
  }
  for (const auto& [name, c] : count)
    if (c > 1) first.erase(name);
  return first;
}

std::string quoted_list(const std::vector<std::string>& names, size_t limit = 5) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < limit; ++i) s += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > limit) s += " and " + std::to_string(names.size() - limit) + " more";
  return s;
}

}  // namespace

NodeMapping map_nodes_by_name(const Skeleton& fitted, const Skeleton& rewritten) {
  NodeMapping map;
  map.node.assign(fitted.size(), -1);
  const auto there = unique_names(rewritten);
  const auto here = unique_names(fitted);
  for (const auto& [name, n] : here) {
    const auto it = there.find(name);
    if (it != there.end()) map.node[n] = it->second;
  }
  return map;
}

void remap_model_nodes(TorqueModel& model, const NodeMapping& map, const Skeleton& fitted, const std::vector<int>& fitted_joints,
                       const std::vector<int>& rewritten_joints, int rewritten_skin, const std::string& file) {
  const std::string where = file + ": /skins/" + std::to_string(rewritten_skin) + "/joints";
  std::vector<std::string> missing;
  auto in_new_skin = [&](int fitted_node) {
    const int n = fitted_node >= 0 && fitted_node < static_cast<int>(map.node.size()) ? map.node[fitted_node] : -1;
    return n >= 0 && std::find(rewritten_joints.begin(), rewritten_joints.end(), n) != rewritten_joints.end();
  };
  std::vector<int> needed = fitted_joints;
  needed.push_back(model.torque_node);
  for (const TorqueChannel& c : model.channels) needed.push_back(c.node);
  needed.insert(needed.end(), model.feature_nodes.begin(), model.feature_nodes.end());
  for (int n : needed)
    if (!in_new_skin(n)) {
      const std::string label = fitted.label(n);
      if (std::find(missing.begin(), missing.end(), label) == missing.end()) missing.push_back(label);
    }
  if (!missing.empty())
    throw Error(where + ": " + std::to_string(missing.size()) +
                " joint(s) of the fitted skin have no joint of the same (unique) name here: " + quoted_list(missing) +
                "; keep the joint names when optimizing (reattach matches joints by name), or fit again on this rig");
  for (int f : model.frame_nodes)
    if (f >= 0 && (f >= static_cast<int>(map.node.size()) || map.node[f] < 0))
      throw Error(file + ": /nodes: the model's frame node " + fitted.label(f) +
                  " has no node of the same (unique) name here; keep node names when optimizing, or fit again on this rig");
  model.torque_node = map.node[model.torque_node];
  for (TorqueChannel& c : model.channels) c.node = map.node[c.node];
  for (int& n : model.feature_nodes) n = map.node[n];
  for (int& n : model.frame_nodes)
    if (n >= 0) n = map.node[n];
}

}  // namespace tsk
