#include "eval/method_comparison.h"

#include <torqueskin/evaluate.h>

#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "fit/pose_space_baseline.h"
#include "model/blend_polynomial.h"

namespace tsk {

namespace {

// Per welded vertex, the squared distance of y from the example's shape.
std::vector<double> squared_errors(const std::vector<Vec3>& y, const Example& e) {
  std::vector<double> sq(y.size());
  for (size_t v = 0; v < y.size(); ++v) sq[v] = (y[v] - e.shape[v]).squaredNorm();
  return sq;
}

}  // namespace

double MethodErrors::mean() const {
  double s = 0.0;
  size_t n = 0;
  for (const auto& e : squared)
    for (double v : e) {
      s += v;
      ++n;
    }
  return n ? s / n : 0.0;
}

std::vector<std::vector<double>> model_squared_errors(const TorqueModel& model, const ExampleSet& fit_set, const ExampleSet& test_set,
                                                      const std::vector<size_t>& test) {
  Evaluator ev(model, fit_set.rig, fit_set.skeleton);
  std::vector<float> pos(3 * fit_set.rig.vertex_count());
  std::vector<std::vector<double>> out;
  for (size_t i : test) {
    const Example& e = test_set.examples[i];
    if (fit_set.several_channels())
      ev.evaluate(e.local.data(), e.torques.data(), e.torques.size(), pos.data(), nullptr);
    else
      ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
    out.push_back(squared_errors(ev.welded_positions(), e));
  }
  return out;
}

namespace {

// The errors on `test` of a model fitted (without progress reports) on `training`.
std::vector<std::vector<double>> fitted_model_errors(const ExampleSet& fit_set, const std::vector<size_t>& training,
                                                     const ExampleSet& test_set, const std::vector<size_t>& test, FitOptions options,
                                                     bool torque_blind) {
  options.progress = nullptr;
  FitVariant variant;
  variant.training = training;
  variant.torque_blind = torque_blind;
  return model_squared_errors(fit_model(fit_set, options, variant, nullptr), fit_set, test_set, test);
}

}  // namespace

std::vector<MethodErrors> baseline_errors(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options) {
  std::vector<MethodErrors> out;
  out.push_back({"torque-blind", fitted_model_errors(fit_set, training, test_set, test, options, true)});
  const PoseSpaceBaseline psd = fit_pose_space_baseline(fit_set, training, options.ridge, options.threads);
  MethodErrors psd_err{"pose-space corrective", {}};
  MethodErrors lbs_err{"LBS", {}};
  std::vector<Vec3> y;
  for (size_t i : test) {
    const Example& e = test_set.examples[i];
    const double tau_hat = normalized_torque(e.torque, fit_set.torque_min, fit_set.torque_max);
    evaluate_pose_space_baseline(psd, fit_set, e.local, &tau_hat, y);
    psd_err.squared.push_back(squared_errors(y, e));
    lbs_err.squared.push_back(squared_errors(e.lbs, e));
  }
  out.push_back(std::move(psd_err));
  out.push_back(std::move(lbs_err));
  return out;
}

std::vector<MethodErrors> compare_methods(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options) {
  std::vector<MethodErrors> out;
  out.push_back({"torque model", fitted_model_errors(fit_set, training, test_set, test, options, false)});
  FitOptions paper = options;
  paper.formulation = Formulation::Paper;
  out.push_back({"paper formulation", fitted_model_errors(fit_set, training, test_set, test, paper, false)});
  for (auto& m : baseline_errors(fit_set, training, test_set, test, options)) out.push_back(std::move(m));
  return out;
}

}  // namespace tsk
