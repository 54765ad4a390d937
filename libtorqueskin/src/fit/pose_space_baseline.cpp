#include "fit/pose_space_baseline.h"

#include <torqueskin/model.h>

#include "fit/example_set.h"
#include "fit/moving_joints.h"
#include "model/pose_features.h"
#include "fit/ridge_regression.h"
#include "util/parallel.h"

namespace tsk {

namespace {

// Inputs [θ̃…; τ̂_1 … τ̂_K; 1] and the blended skinning matrix of every welded vertex at a pose.
VecX inputs_of(const PoseSpaceBaseline& b, const std::vector<Mat4>& local, const double* tau_hat) {
  VecX z(b.inputs);
  std::vector<double> x(TorqueModel::kTermsPerJoint * b.feature_nodes.size() + 1);
  pose_features(b.feature_nodes, b.feature_rest_rotation, local.data(), x.data());
  for (size_t i = 0; i + 1 < x.size(); ++i) z[i] = x[i];
  for (int k = 0; k < b.channels; ++k) z[b.inputs - 1 - b.channels + k] = tau_hat[k];
  z[b.inputs - 1] = 1.0;
  return z;
}

void blended_matrices(const ExampleSet& set, const std::vector<Mat4>& local, std::vector<Eigen::Matrix<double, 3, 4>>& out) {
  std::vector<Mat4> world, jm;
  compute_world(set.skeleton, local, world);
  joint_matrices(set.rig, world, jm);
  out.resize(set.weld.size());
  for (size_t v = 0; v < set.weld.size(); ++v) {
    const uint32_t g = set.weld.representative[v];
    out[v].setZero();
    for (uint32_t i = set.rig.influence_offset[g]; i < set.rig.influence_offset[g + 1]; ++i)
      out[v] += set.rig.influence_weight[i] * jm[set.rig.influence_joint[i]].topRows<3>();
  }
}

}  // namespace

PoseSpaceBaseline fit_pose_space_baseline(const ExampleSet& set, const std::vector<size_t>& training, double ridge, int threads) {
  PoseSpaceBaseline b;
  b.feature_nodes = moving_joints(set);
  for (int j : b.feature_nodes) b.feature_rest_rotation.push_back(Quat(rotation_part(set.skeleton.rest_local[j])).normalized());
  b.channels = static_cast<int>(set.channels.size());
  b.inputs = TorqueModel::kTermsPerJoint * static_cast<int>(b.feature_nodes.size()) + b.channels + 1;
  const size_t nv = set.weld.size(), nt = training.size();
  MatX Z(nt, b.inputs);
  // Rest-space targets: δ = M⁻¹ (y − LBS), M the vertex's blended 3×3.
  std::vector<std::vector<Vec3>> delta(nt, std::vector<Vec3>(nv));
  std::vector<Eigen::Matrix<double, 3, 4>> M;
  for (size_t t = 0; t < nt; ++t) {
    const Example& e = set.examples[training[t]];
    std::vector<double> tau(set.channels.size());
    for (size_t k = 0; k < tau.size(); ++k) tau[k] = set.tau_hat(training[t], k);
    Z.row(t) = inputs_of(b, e.local, tau.data()).transpose();
    blended_matrices(set, e.local, M);
    for (size_t v = 0; v < nv; ++v) delta[t][v] = M[v].leftCols<3>().inverse() * (e.shape[v] - e.lbs[v]);
  }
  b.coefficients.assign(nv * 3 * b.inputs, 0.0);
  parallel_for(nv, resolve_threads(threads), [&](size_t v) {
    MatX Y(nt, 3);
    for (size_t t = 0; t < nt; ++t) Y.row(t) = delta[t][v].transpose();
    const MatX C = fit_ridge(Z, Y, ridge, true);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < b.inputs; ++c) b.coefficients[(v * 3 + r) * b.inputs + c] = C(r, c);
  });
  return b;
}

void evaluate_pose_space_baseline(const PoseSpaceBaseline& b, const ExampleSet& set, const std::vector<Mat4>& local, const double* tau_hat,
                                  std::vector<Vec3>& out) {
  const VecX z = inputs_of(b, local, tau_hat);
  std::vector<Eigen::Matrix<double, 3, 4>> M;
  blended_matrices(set, local, M);
  out.resize(set.weld.size());
  for (size_t v = 0; v < set.weld.size(); ++v) {
    Vec3 d = Vec3::Zero();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < b.inputs; ++c) d[r] += b.coefficients[(v * 3 + r) * b.inputs + c] * z[c];
    out[v] = M[v].leftCols<3>() * (set.bind[v] + d) + M[v].col(3);
  }
}

}  // namespace tsk
