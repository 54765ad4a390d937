// The baseline users would otherwise pick (docs/method.md §8 last point): SMPL-style pose-space correctives
// with torque added. Each welded vertex gets a rest-space offset linear in the pose features and the
// normalised torque, δ_v(q, τ) = C_v [θ̃…; τ̂; 1], applied before skinning: y_v = LBS_v(x_v + δ_v).
// With several torque channels every channel's τ̂_k is an input: [θ̃…; τ̂_1 … τ̂_K; 1].
// Fitted by ridge least squares on the same examples as the torque model.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

struct ExampleSet;

struct PoseSpaceBaseline {
  std::vector<int> feature_nodes;
  std::vector<Quat> feature_rest_rotation;
  int channels = 1;
  int inputs = 0;                    // 9·#feature joints + channels + 1
  std::vector<double> coefficients;  // per welded vertex: 3 × inputs, row-major
};

PoseSpaceBaseline fit_pose_space_baseline(const ExampleSet& set, const std::vector<size_t>& training, double ridge, int threads = 0);

// Welded positions of the baseline at a pose and normalised torques (b.channels values).
void evaluate_pose_space_baseline(const PoseSpaceBaseline& b, const ExampleSet& set, const std::vector<Mat4>& local, const double* tau_hat,
                                  std::vector<Vec3>& out);

}  // namespace tsk
