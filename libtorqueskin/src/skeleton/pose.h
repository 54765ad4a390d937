// A pose read from a glTF file: the local transform of every node of a skeleton, matched by node name.
// Examples, held-out sets and `pose` files all go through this one matcher.
#pragma once
#include <torqueskin/skeleton.h>

#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

// The examples of a pose file (or any glTF) as local transforms of the rig's nodes, matched by name
// (unnamed nodes by index when the node counts agree). Skin joints the file lacks are refused, or
// kept at rest with a warning under MissingJoints::rest (<torqueskin/pose.h>); other names it lacks
// keep their rest transform; names it has that the rig lacks are reported in `warnings`. A node
// transform that is not finite is refused naming /nodes/N.
std::vector<Mat4> pose_from_asset(const tinygltf::Model& pose, const std::string& file, const Skeleton& rig_skeleton,
                                  std::vector<std::string>* warnings);

}  // namespace tsk
