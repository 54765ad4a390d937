// The predictors and per-example weights fitted together on every training example (docs/method.md
// §10), alternating until the objective stops improving:
//   (a) both predictor sets given the weights: ridge least squares, y_i = A x_i + w_i B x_i
//       (fit/predictor_pair.h), P_min = A, P_max = A + B, rotation rows with w_r, scale/shear rows with w_s;
//   (b) the weights given the predictors: Ceres per example (fit/example_blend_weights.h);
//   (c) the weights normalised (mean 0 over the examples at the minimum torque, 1 at the maximum),
//       which fixes the freedom w → αw + β that A and B absorb, so the blend polynomials fitted to
//       them afterwards run from f(0) ≈ 0 to f(1) ≈ 1.
// The first step starts from w_i = τ̂_i. The result keeps the best iterate's predictors and the weights
// fitted to them. The polynomials are fitted afterwards (any degree: the predictors do not depend on it).
#pragma once
#include <torqueskin/fit.h>
#include <torqueskin/model.h>

#include <string>
#include <vector>

#include "fit/gradient_sample.h"

namespace tsk {

constexpr int kAlternatingMaxIterations = 25;
constexpr int kAlternatingBlendDegree = 3;      // the pinned polynomials of step (c) (fewer distinct torques: lower)
constexpr double kAlternatingTolerance = 1e-3;  // relative improvement of the objective

struct AlternatingFitResult {
  std::vector<double> w_r, w_s;   // per training example, fitted to the kept predictors
  std::vector<double> objective;  // per iteration (fit/example_blend_weights.h blend_objective)
  int kept_iteration = 0;
  bool converged = false;  // the last iteration improved the objective by less than the tolerance
};

struct AlternatingFitInput {
  const MatX& X;                               // nt × F pose features
  const std::vector<GradientSample>& samples;  // [triangle * nt + example]
  size_t nt;
  const std::vector<double>& tau_hat;  // per training example
  const std::vector<size_t>& at_min;   // positions (in 0..nt) of the examples at either torque end
  const std::vector<size_t>& at_max;
  int max_passes = kAlternatingMaxIterations;
};

// Writes model.predictor_min / predictor_max (every active triangle). `model` must have its active
// triangles, areas and feature joints.
AlternatingFitResult fit_predictors_alternating(const AlternatingFitInput& in, const FitOptions& options, int threads, TorqueModel& model);

}  // namespace tsk
