#include <torqueskin/fitted_asset.h>

#include <tiny_gltf.h>

#include "extension/tsk_extension.h"
#include "io/gltf_load.h"
#include "skeleton/pose.h"

namespace tsk {

FittedAsset load_fitted_asset(const std::string& path) {
  FittedAsset a;
  a.file = path;
  a.gltf = std::make_shared<tinygltf::Model>();
  load_gltf(path, *a.gltf, &a.warnings);
  a.skeleton = read_skeleton(*a.gltf, path);
  a.model = read_tsk_extension(*a.gltf, path);
  a.geometry = read_mesh_geometry(*a.gltf, a.model.mesh_node, path);
  if (a.geometry.vertex_count() != a.model.gltf_vertex_count)
    throw Error(path + ": TSK_torque_skinning describes " + std::to_string(a.model.gltf_vertex_count) + " vertices but mesh node " +
                std::to_string(a.model.mesh_node) + " has " + std::to_string(a.geometry.vertex_count()) + "; was the mesh edited after fitting? Fit again");
  return a;
}

std::vector<Mat4> load_pose(const std::string& path, const Skeleton& skeleton, std::vector<std::string>* warnings) {
  tinygltf::Model pose;
  load_gltf(path, pose, warnings);
  return pose_from_asset(pose, path, skeleton, warnings);
}

}  // namespace tsk
