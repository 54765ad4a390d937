// Per-example blend weights w_r, w_s for a model's predictors (the paper Fig. 2): where between the
// min and max predictions each training example's gradients lie, over all active triangles,
// area-weighted (the per-example solves are fit/blend_weights.h).
#pragma once
#include <torqueskin/fit.h>
#include <torqueskin/model.h>
#include <torqueskin/types.h>

#include <vector>

#include "fit/gradient_sample.h"

namespace tsk {

// Weights are kept within these bounds: where the min and max predictions nearly agree a weight is
// barely determined and can run off to huge values that would wreck the polynomial fit, and the
// run-time blend clamps to [0, 1] anyway.
constexpr double kBlendWeightLow = -1.0, kBlendWeightHigh = 2.0;

// X: one row of pose features per training example; samples: [triangle * nt + example]. Writes
// w_r[t], w_s[t] for t < nt (all cores; deterministic).
void fit_example_blend_weights(const TorqueModel& model, const MatX& X, const std::vector<GradientSample>& samples, size_t nt, int threads,
                               const FitOptions& options, std::vector<double>& w_r, std::vector<double>& w_s);

// The fit's objective for per-example weights: Σ_t Σ_k a_k (angle(slerp(ρ_min, ρ_max, w_r[t]), ρ_tk)² +
// ‖(1 − w_s[t]) s_min + w_s[t] s_max − s_tk‖²), the predictions as run time computes them. For
// rest-linear the rotation term is ‖(1 − w_r[t]) r_min + w_r[t] r_max − r_tk‖² (its rows blend linearly),
// and fit_example_blend_weights fits w_r to that term.
double blend_objective(const TorqueModel& model, const MatX& X, const std::vector<GradientSample>& samples, size_t nt, int threads,
                       const std::vector<double>& w_r, const std::vector<double>& w_s);

}  // namespace tsk
