// The node hierarchy of a glTF asset: parents, names, stored (rest) local transforms, and world
// transforms for any set of local transforms. glTF's rules: world = world(parent) · local, local from
// `matrix` or from T·R·S.
//
// Shapes: every per-node array has Skeleton::size() entries, indexed by glTF node index. Mat4 is a
// column-major affine 4×4 (Eigen). A Skeleton comes from load_fitted_asset (fitted_asset.h) or an
// ExampleSet (examples.h); poses for it from load_pose (pose.h).
#pragma once
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tsk {

struct Skeleton {
  std::vector<int> parent;        // per node, −1 for roots
  std::vector<std::string> name;  // per node ("" when unnamed)
  std::vector<Mat4> rest_local;   // per node: its stored transform (the rest pose)
  std::vector<int> order;         // all nodes, parents before children
  // The nodes a pose must give (the skinned mesh's joints), set where the skeleton is read with its
  // mesh (load_fitted_asset, load_example_set); empty = no node is required.
  std::vector<int> skin_joints;

  size_t size() const { return parent.size(); }
  // Node index with this name, or −1. With `allow_index`, a decimal string is taken as a node index.
  int find(const std::string& name_or_index, bool allow_index = true) const;
  // Human-readable label for messages: the name, or "#<index>" when unnamed.
  std::string label(int node) const;
};

// world[i] = world[parent] · local[i] for every node: the one place the hierarchy is walked.
// The pointer form writes skeleton.size() matrices and never allocates (per-frame code uses it).
void compute_world(const Skeleton& skeleton, const Mat4* local, Mat4* world);
void compute_world(const Skeleton& skeleton, const std::vector<Mat4>& local, std::vector<Mat4>& world);

// Rotation part of an affine 4×4 (the polar rotation of its 3×3, so scale is removed).
Mat3 rotation_part(const Mat4& m);

}  // namespace tsk
