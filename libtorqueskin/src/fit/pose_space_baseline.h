// The baseline users would otherwise pick (docs/method.md §8 last point): SMPL-style pose-space correctives
// with torque added. Each welded vertex gets a rest-space offset linear in the pose features and the
// normalised torque, δ_v(q, τ) = C_v [θ̃…; τ̂; 1], applied before skinning: y_v = LBS_v(x_v + δ_v).
// Fitted by ridge least squares on the same examples as the torque model.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

struct ExampleSet;

struct PoseSpaceBaseline {
  std::vector<int> feature_nodes;
  std::vector<Quat> feature_rest_rotation;
  int inputs = 0;                    // 3·#features + 2
  std::vector<double> coefficients;  // per welded vertex: 3 × inputs, row-major
};

PoseSpaceBaseline fit_pose_space_baseline(const ExampleSet& set, const std::vector<size_t>& training, double ridge, int threads = 0);

// Welded positions of the baseline at example `i`'s pose and torque.
void evaluate_pose_space_baseline(const PoseSpaceBaseline& b, const ExampleSet& set, const std::vector<Mat4>& local, double tau_hat,
                                  std::vector<Vec3>& out);

}  // namespace tsk
