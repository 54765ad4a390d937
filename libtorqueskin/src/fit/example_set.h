// The training data of a fit (public: <torqueskin/examples.h>), and the private helpers the fit and
// the evaluation share: LBS of the welded vertices, and poses read from a loaded glTF.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/types.h>

#include <string>
#include <vector>

#include "io/manifest.h"
#include "mesh/weld.h"

namespace tinygltf {
class Model;
}

namespace tsk {

// LBS of the welded vertices at the given local transforms (per rig node). Allocation happens in `out`.
void skin_welded(const ExampleSet& set, const std::vector<Mat4>& local, std::vector<Vec3>& out);

// The examples of a pose file (or any glTF) as local transforms of the rig's nodes, matched by name
// (unnamed nodes by index when the node counts agree). Names the file lacks keep their rest
// transform; names it has that the rig lacks are reported in `warnings`.
std::vector<Mat4> pose_from_asset(const tinygltf::Model& pose, const std::string& file, const Skeleton& rig_skeleton,
                                  std::vector<std::string>* warnings);

}  // namespace tsk
