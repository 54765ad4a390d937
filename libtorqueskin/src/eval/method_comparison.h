// Accuracy of the torque model against what users would otherwise run, on the same examples:
// plain LBS, the torque-blind predictor (one predictor set on all examples), the pose-space
// corrective baseline, and the paper's formulation. Errors are per-vertex squared distances on the
// welded surface between the method's result at (q_i, τ_i) and the example shape y_i (the paper §IV).
#pragma once
#include <torqueskin/fit.h>

#include <string>
#include <vector>

namespace tsk {

struct ExampleSet;

struct MethodErrors {
  std::string method;
  std::vector<std::vector<double>> squared;  // [test example][welded vertex]
  double mean() const;                       // mean over examples and vertices
};

// Squared errors of a fitted model on examples `test` of `test_set` (same rig as the fit).
std::vector<std::vector<double>> model_squared_errors(const TorqueModel& model, const ExampleSet& fit_set, const ExampleSet& test_set,
                                                      const std::vector<size_t>& test);

// The baselines alone, fitted on `training` and measured on `test`: torque-blind, pose-space
// corrective, LBS (in that order). `options` are the torque model's (ridge, threads, anchors).
std::vector<MethodErrors> baseline_errors(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options);

// Fits every method on `training` of `fit_set` and measures it on `test` of `test_set`. `options`
// are the torque model's; the variants change only what makes them variants.
std::vector<MethodErrors> compare_methods(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options);

}  // namespace tsk
