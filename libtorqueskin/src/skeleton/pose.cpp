#include "skeleton/pose.h"

#include <tiny_gltf.h>

#include "skeleton/gltf_read.h"

namespace tsk {

std::vector<Mat4> pose_from_asset(const tinygltf::Model& pose, const std::string& file, const Skeleton& rig,
                                  std::vector<std::string>* warnings) {
  std::vector<Mat4> local = rig.rest_local;
  bool any_named = false;
  for (const auto& n : rig.name) any_named |= !n.empty();
  if (!any_named && pose.nodes.size() == rig.size()) {
    for (size_t i = 0; i < rig.size(); ++i) local[i] = node_local_matrix(pose, static_cast<int>(i));
    return local;
  }
  std::vector<std::string> unknown;
  for (size_t i = 0; i < pose.nodes.size(); ++i) {
    const std::string& nm = pose.nodes[i].name;
    if (nm.empty()) continue;
    const int r = rig.find(nm, false);
    if (r < 0) {
      unknown.push_back(nm);
      continue;
    }
    local[r] = node_local_matrix(pose, static_cast<int>(i));
  }
  if (!unknown.empty() && warnings) {
    std::string list;
    for (size_t i = 0; i < unknown.size() && i < 5; ++i) list += (i ? ", " : "") + unknown[i];
    warnings->push_back(file + ": " + std::to_string(unknown.size()) + " node name(s) not in the rig were ignored: " + list +
                        (unknown.size() > 5 ? ", ..." : ""));
  }
  return local;
}

}  // namespace tsk
