#include <torqueskin/fitted_asset.h>

#include <tiny_gltf.h>

#include "animation/gltf_keyframes.h"
#include "extension/mesh_consistency.h"
#include "extension/tsk_extension.h"
#include "io/gltf_document.h"
#include "io/gltf_load.h"
#include "skeleton/pose.h"

namespace tsk {

namespace {

// The node the caller asked for, or the only one carrying the extension (-1: let the reader say
// that none does).
int choose_node(const tinygltf::Model& gltf, const Skeleton& skeleton, const std::string& file, const std::string& wanted) {
  const std::vector<int> nodes = nodes_with_tsk_extension(gltf);
  auto list = [&] {
    std::string s;
    for (int n : nodes) s += (s.empty() ? "" : ", ") + (skeleton.name[n].empty() ? "#" + std::to_string(n) : "'" + skeleton.name[n] + "'");
    return s;
  };
  if (wanted.empty()) {
    if (nodes.size() > 1)
      throw Error(file + ": several nodes carry TSK_torque_skinning (" + list() + "); pass the name or index of the node to load");
    return -1;
  }
  const int node = skeleton.find(wanted, true);
  if (node < 0)
    throw Error(file + ": no node is named '" + wanted + "' (nodes carrying TSK_torque_skinning: " + (nodes.empty() ? "none" : list()) +
                ")");
  for (int n : nodes)
    if (n == node) return node;
  throw Error(file + ": node " + skeleton.label(node) +
              " does not carry TSK_torque_skinning (nodes carrying it: " + (nodes.empty() ? "none" : list()) + ")");
}

void read_fitted_asset(FittedAsset& a, GltfDocument& doc, const std::string& json_text, const std::string& path,
                       const FittedAssetOptions& options) {
  const tinygltf::Model& gltf = doc.model;
  a.skeleton = read_skeleton(gltf, path);
  a.model = read_tsk_extension(gltf, path, choose_node(gltf, a.skeleton, path, options.node));
  a.geometry = read_mesh_geometry(gltf, a.model.mesh_node, path);
  a.skeleton.skin_joints = a.geometry.joints;  // every pose must give these
  if (a.geometry.vertex_count() != a.model.gltf_vertex_count)
    throw Error(path + ": TSK_torque_skinning describes " + std::to_string(a.model.gltf_vertex_count) + " vertices but mesh node " +
                std::to_string(a.model.mesh_node) + " has " + std::to_string(a.geometry.vertex_count()) +
                "; was the mesh edited after fitting? Fit again");
  // Another tool's edit after the fit (a vertex reorder, altered indices) is refused with lint's code.
  ThrowingSink stale(path);
  check_extension_against_mesh(a.model, a.geometry, a.skeleton,
                               "/nodes/" + std::to_string(a.model.mesh_node) + "/extensions/TSK_torque_skinning", stale);
  // Every clip, checked once here (a clip that animates the model's morph weights is refused too).
  doc.clips = read_asset_clips(gltf, json_text, path, a.model);
}

}  // namespace

FittedAsset load_fitted_asset(const std::string& path, const FittedAssetOptions& options) {
  FittedAsset a;
  a.file = path;
  auto doc = std::make_shared<GltfDocument>();
  std::string json_text;
  load_gltf_with_json(path, doc->model, &a.warnings, json_text);
  a.document = doc;
  read_fitted_asset(a, *doc, json_text, path, options);
  return a;
}

FittedAsset load_fitted_asset_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                          const FittedAssetOptions& options) {
  FittedAsset a;
  a.file = name;
  auto doc = std::make_shared<GltfDocument>();
  std::string json_text;
  load_gltf_from_memory(bytes, name, base_dir, doc->model, &a.warnings, nullptr, &json_text);
  a.document = doc;
  read_fitted_asset(a, *doc, json_text, name, options);
  return a;
}

}  // namespace tsk
