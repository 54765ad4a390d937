// load_pose (<torqueskin/pose.h>): a glTF's nodes as local transforms of a rig.
#include <torqueskin/pose.h>

#include <tiny_gltf.h>

#include "skeleton/pose.h"
#include "io/gltf_load.h"

namespace tsk {

std::vector<Mat4> load_pose(const std::string& path, const Skeleton& skeleton, std::vector<std::string>* warnings) {
  tinygltf::Model pose;
  load_gltf(path, pose, warnings);
  return pose_from_asset(pose, path, skeleton, warnings);
}

std::vector<Mat4> load_pose_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                        const Skeleton& skeleton, std::vector<std::string>* warnings) {
  tinygltf::Model pose;
  load_gltf_from_memory(bytes, name, base_dir, pose, warnings);
  return pose_from_asset(pose, name, skeleton, warnings);
}

}  // namespace tsk
