// A fitted asset loaded for evaluation: its node hierarchy, the skinned mesh's geometry and the
// TSK_torque_skinning model — everything an Evaluator needs.
#pragma once
#include <torqueskin/model.h>

#include <memory>
#include <string>
#include <vector>

#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tinygltf {
class Model;
}

namespace tsk {

struct FittedAsset {
  std::string file;
  std::shared_ptr<tinygltf::Model> gltf;
  Skeleton skeleton;
  MeshGeometry geometry;
  TorqueModel model;
  std::vector<std::string> warnings;
};

// Throws tsk::Error naming the file when it is not a fitted asset or its extension is inconsistent.
FittedAsset load_fitted_asset(const std::string& path);

// Local transforms of every node of `skeleton` from a pose file (matched by node name).
std::vector<Mat4> load_pose(const std::string& path, const Skeleton& skeleton, std::vector<std::string>* warnings);

}  // namespace tsk
