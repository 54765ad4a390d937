// The several-channel fit (docs/method.md §13): one base predictor A and, per torque channel k, a
// delta predictor B_k on the triangles the channel affects, fitted on every training example:
//   y_i = A x_i + Σ_k w_ik B_k x_i      (rotation rows with w_r,ik, scale/shear rows with w_s,ik),
// alternating as the one-channel fit does (fit/alternating_fit.h):
//   (a) A and the B_k given the weights: ridge least squares per triangle; triangles covered by the
//       same channels share one solve operator (fit/predictor_pair.h's form, one block per channel);
//   (b) the weights given the predictors: per example, a K × K linear least-squares problem over all
//       active triangles (area-weighted; the rest-linear rows are linear in the weights);
//   (c) per channel a pinned polynomial through (τ̂_ik, w_ik), f(0) = 0 and f(1) = 1.
// Each channel's triangles are found first, by a screening regression of every triangle's targets on
// the joints' angles and the channels' torques: where channel k's torque effect is significant and
// reaches kChannelRegionFraction of its largest, grown by one ring (channel_regions). Outside them B_k
// is zero, so loading one channel leaves the gradients elsewhere as they are.
#pragma once
#include <torqueskin/fit.h>
#include <torqueskin/model.h>

#include <vector>

#include "fit/gradient_sample.h"

namespace tsk {

constexpr double kChannelRegionFraction = 0.02;
constexpr int kChannelRegionRings = 1;         // 2 and 3 rings measured no better separation on makehuman_body
constexpr double kChannelSignificance = 27.9;  // χ²₉ at 99.9%: a channel's effect on a triangle above its noise

struct ChannelFitInput {
  const MatX& X;                               // nt × F pose features
  const std::vector<GradientSample>& samples;  // [triangle * nt + example], rest-linear targets
  size_t nt;
  const MatX& tau_hat;  // nt × K normalised torques
  int max_passes;
};

struct ChannelFitResult {
  MatX w_r, w_s;                  // nt × K, fitted to the kept predictors
  std::vector<double> objective;  // per iteration
  bool converged = false;
};

// Writes model.predictor_min (A; predictor_max is left empty) and, for each of model.channels (whose
// node, unit and range the caller set), its triangles and predictor_delta. `model` must have its
// active triangles, areas, triangles and feature joints.
ChannelFitResult fit_channels_alternating(const ChannelFitInput& in, const FitOptions& options, int threads, TorqueModel& model);

}  // namespace tsk
