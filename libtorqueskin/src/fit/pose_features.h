// Pose features x(q) = [θ̃_0; θ̃_1; …; 1] (METHOD.md §8 "Frames" and "One joint per triangle"):
// θ̃_j = log(R_local,j(q) · R_rest,jᵀ), the joint's rotation relative to its rest rotation in its
// parent's frame, for every joint that moves in the examples, plus a bias term (at maximum torque the
// muscle already bulges at the rest angle).
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

struct ExampleSet;

// The skin joints (node indices, ascending) whose local rotation differs from rest by more than
// `min_angle` radians in at least one example.
std::vector<int> moving_joints(const ExampleSet& set, double min_angle = 1e-4);

// x (3·#nodes + 1 entries) from per-node local transforms. Allocation-free.
void pose_features(const std::vector<int>& nodes, const std::vector<Quat>& rest_rotation, const Mat4* local, double* x);

// θ̃ of one joint.
Vec3 relative_rotation(const Mat4& local, const Quat& rest_rotation);

}  // namespace tsk
