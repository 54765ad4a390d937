#include "skeleton/pose.h"

#include <tiny_gltf.h>

#include <atomic>

#include <torqueskin/pose.h>

#include "skeleton/gltf_read.h"

namespace tsk {

namespace {

std::atomic<MissingJoints> g_missing_joints{MissingJoints::refuse};

// "'a', 'b', 'c' and 2 more": the first few of a list, for a one-line message.
std::string first_few(const std::vector<std::string>& items) {
  constexpr size_t kShown = 5;
  std::string list;
  for (size_t i = 0; i < items.size() && i < kShown; ++i) list += (i ? ", " : "") + items[i];
  if (items.size() > kShown) list += " and " + std::to_string(items.size() - kShown) + " more";
  return list;
}

// Refuses (or, with MissingJoints::rest, warns about) the skin joints the file did not give.
void check_skin_joints(const tinygltf::Model& pose, const std::string& file, const Skeleton& rig, const std::vector<char>& given,
                       std::vector<std::string>* warnings) {
  std::vector<std::string> missing;
  for (int j : rig.skin_joints)
    if (j >= 0 && j < static_cast<int>(rig.size()) && !given[j]) missing.push_back(rig.label(j));
  if (missing.empty()) return;
  size_t unnamed = 0;
  for (const auto& n : pose.nodes) unnamed += n.name.empty();
  const std::string what = std::to_string(missing.size()) + " of the rig's " + std::to_string(rig.skin_joints.size()) +
                           " skin joints (matched by node name; the file has " + std::to_string(pose.nodes.size()) + " nodes, " +
                           std::to_string(unnamed) + " unnamed): " + first_few(missing);
  if (missing_joints() == MissingJoints::refuse)
    throw Error(file + ": lacks " + what +
                "; give every joint of the rig's skin a node with its name, or pass --missing-joints rest to keep the missing "
                "ones at their rest transform");
  if (warnings) warnings->push_back(file + ": lacks " + what + "; kept at their rest transform (--missing-joints rest)");
}

Mat4 finite_local_matrix(const tinygltf::Model& pose, int node, const std::string& file) {
  Mat4 m = node_local_matrix(pose, node);
  if (!m.allFinite())
    throw Error(file + ": /nodes/" + std::to_string(node) +
                ": its matrix / translation / rotation / scale holds a value that is not a finite number; fix the exporter");
  return m;
}

}  // namespace

void set_missing_joints(MissingJoints policy) { g_missing_joints.store(policy); }
MissingJoints missing_joints() { return g_missing_joints.load(); }

std::vector<Mat4> pose_from_asset(const tinygltf::Model& pose, const std::string& file, const Skeleton& rig,
                                  std::vector<std::string>* warnings) {
  std::vector<Mat4> local = rig.rest_local;
  std::vector<char> given(rig.size(), 0);
  bool any_named = false;
  for (const auto& n : rig.name) any_named |= !n.empty();
  if (!any_named && pose.nodes.size() == rig.size()) {
    for (size_t i = 0; i < rig.size(); ++i) local[i] = finite_local_matrix(pose, static_cast<int>(i), file);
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
    local[r] = finite_local_matrix(pose, static_cast<int>(i), file);
    given[r] = 1;
  }
  check_skin_joints(pose, file, rig, given, warnings);
  if (!unknown.empty() && warnings) {
    std::string list;
    for (size_t i = 0; i < unknown.size() && i < 5; ++i) list += (i ? ", " : "") + unknown[i];
    warnings->push_back(file + ": " + std::to_string(unknown.size()) + " node name(s) not in the rig were ignored: " + list +
                        (unknown.size() > 5 ? ", ..." : ""));
  }
  return local;
}

}  // namespace tsk
