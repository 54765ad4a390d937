#include "fit/alternating_fit.h"

#include <algorithm>
#include <limits>
#include <string>

#include "fit/blend_polynomial.h"
#include "fit/example_blend_weights.h"
#include "fit/predictor_pair.h"
#include "util/parallel.h"

namespace tsk {

namespace {

// Step (a): every active triangle's two predictors from the current weights.
void fit_predictor_pairs(const AlternatingFitInput& in, const std::vector<double>& w_r, const std::vector<double>& w_s,
                         const FitOptions& opt, int threads, TorqueModel& model) {
  const size_t na = model.active_triangles.size();
  const int F = model.feature_count();
  const PredictorPairOperator rot = predictor_pair_operator(in.X, w_r, opt.ridge);
  const PredictorPairOperator scale = predictor_pair_operator(in.X, w_s, opt.ridge);
  model.predictor_min.assign(9 * F * na, 0.f);
  model.predictor_max.assign(9 * F * na, 0.f);
  parallel_for(na, threads, [&](size_t k) {
    MatX Yr(in.nt, 3), Ys(in.nt, 6);
    for (size_t t = 0; t < in.nt; ++t) {
      const GradientSample& g = in.samples[k * in.nt + t];
      Yr.row(t) = g.r.transpose();
      Ys.row(t) = g.s.transpose();
    }
    float* pmin = &model.predictor_min[9 * F * k];
    float* pmax = &model.predictor_max[9 * F * k];
    apply_predictor_pair(rot, Yr, 0, pmin, pmax);
    apply_predictor_pair(scale, Ys, 3, pmin, pmax);
  });
}

size_t distinct_count(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return static_cast<size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

}  // namespace

AlternatingFitResult fit_predictors_alternating(const AlternatingFitInput& in, const FitOptions& opt, int threads, TorqueModel& model) {
  AlternatingFitResult result;
  const int degree = std::min<int>(kAlternatingBlendDegree, static_cast<int>(distinct_count(in.tau_hat)) - 1);
  std::vector<double> f_r = {0.0, 1.0}, f_s = {0.0, 1.0};  // f(τ̂) = τ̂ to start
  std::vector<double> w_r(in.nt), w_s(in.nt), fitted_r(in.nt), fitted_s(in.nt);
  std::vector<float> best_min, best_max;
  double best = std::numeric_limits<double>::infinity();
  for (int it = 0; it < in.max_passes; ++it) {
    for (size_t t = 0; t < in.nt; ++t) {
      w_r[t] = evaluate_blend_polynomial(f_r, in.tau_hat[t]);
      w_s[t] = evaluate_blend_polynomial(f_s, in.tau_hat[t]);
    }
    fit_predictor_pairs(in, w_r, w_s, opt, threads, model);  // (a)
    const double objective = blend_objective(model, in.X, in.samples, in.nt, threads, w_r, w_s);
    result.objective.push_back(objective);
    const bool small_step = !(objective < best * (1.0 - kAlternatingTolerance));
    if (objective < best) {
      best = objective;
      best_min = model.predictor_min;
      best_max = model.predictor_max;
      result.kept_iteration = it;
    }
    if (small_step) {
      result.converged = true;
      break;
    }
    fit_example_blend_weights(model, in.X, in.samples, in.nt, threads, opt, fitted_r, fitted_s);  // (b)
    f_r = fit_pinned_blend_polynomial(in.tau_hat, fitted_r, degree);                              // (c)
    f_s = fit_pinned_blend_polynomial(in.tau_hat, fitted_s, degree);
  }
  // No pass gave a finite objective (degenerate examples: NaN gradients or weights): nothing to keep.
  if (best_min.empty())
    throw Error("the fit of predictors and blend weights gives no finite objective (" + std::to_string(result.objective.front()) +
                "); the examples' shapes or poses are degenerate (check them with `torqueskin inspect`)");
  model.predictor_min = std::move(best_min);
  model.predictor_max = std::move(best_max);
  // The weights the output polynomials are fitted to: those of the kept predictors.
  result.w_r.resize(in.nt);
  result.w_s.resize(in.nt);
  fit_example_blend_weights(model, in.X, in.samples, in.nt, threads, opt, result.w_r, result.w_s);
  return result;
}

}  // namespace tsk
