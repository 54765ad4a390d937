// The fit's variants and diagnostics for the evaluation (eval/) and the tests: not part of the
// public FitOptions / FitReport.
#pragma once
#include <torqueskin/fit.h>

#include <cstdint>
#include <vector>

#include "model/cholesky_factor.h"

namespace tsk {

struct FitVariant {
  bool torque_blind = false;     // baseline: one predictor set on all examples, no blend
  std::vector<size_t> training;  // example indices to fit on; empty = all
  // At most this many passes of the alternating fit (0: kAlternatingMaxIterations). The formulation
  // choice's folds use fewer: they only rank the formulations.
  int max_alternating_passes = 0;
};

struct FitDiagnostics {
  // The double-precision factor (the asset stores float32), for measuring the float32 accuracy.
  CholeskyFactor<double> factor64;
};

// fit_model with a variant; `diagnostics` (may be null) receives what only tests measure.
TorqueModel fit_model(const ExampleSet& set, const FitOptions& options, const FitVariant& variant, FitReport* report,
                      FitDiagnostics* diagnostics = nullptr);

}  // namespace tsk
