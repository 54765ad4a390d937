// Pose features x(q) (docs/method.md §8 "Frames" and "One joint per triangle"): for every joint j that moves
// in the examples, θ̃_j = log(R_local,j(q) · R_rest,jᵀ) — its rotation relative to rest, in its parent's
// frame — and its quadratic terms, [θx, θy, θz, θx², θy², θz², θxθy, θxθz, θyθz]; then a bias 1 (at
// maximum torque the muscle already bulges at the rest angle). Why quadratic: over a 120° flexion the
// LBS-relative gradient of the elbow region is visibly curved in the angle, and a linear predictor
// trained on six examples per torque end cannot follow it (held-out MSE/LBS on samples/arm 0.074 linear
// vs 0.027 quadratic; the paper's own predictors stay linear: they use the linear terms only).
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

// x (9·#nodes + 1 entries) from per-node local transforms. Allocation-free.
void pose_features(const std::vector<int>& nodes, const std::vector<Quat>& rest_rotation, const Mat4* local, double* x);

// θ̃ of one joint.
Vec3 relative_rotation(const Mat4& local, const Quat& rest_rotation);

// The paper formulation's frame of a triangle whose joint is node n: its world rotation relative to
// its rest world rotation, R_world(n) · R_rest_world(n)ᵀ (the fit, the CPU evaluator and the GPU frame
// input all form it here).
Mat3 frame_rotation(const Mat4& world, const Mat3& rest_world_rotation);

}  // namespace tsk
