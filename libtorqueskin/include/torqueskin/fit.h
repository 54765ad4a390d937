// Fitting a torque-skinning model from examples (the paper §III; docs/method.md §§2–5, 8).
#pragma once
#include <torqueskin/model.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace tsk {

struct ExampleSet;

struct FitOptions {
  Formulation formulation = Formulation::LbsRelative;
  int fr_degree = 2, fs_degree = 2;  // blend polynomial degrees, 1..3
  double anchor_threshold = 0.01;    // anchors: LBS error ≤ this × the largest (docs/method.md §8)
  int free_rings = 1;                // rings of neighbours added around the free region
  double ridge = 1e-2;               // relative ridge of the predictors
  int threads = 0;                   // 0 = all cores
  bool torque_blind = false;         // baseline: one predictor set on all examples, no blend
  std::vector<size_t> training;      // example indices to fit on; empty = all
  // Called with a stage name and its completed fraction (0..1); may be empty.
  std::function<void(const char* stage, double fraction)> progress;
};

struct FitReport {
  std::vector<std::pair<std::string, double>> stage_seconds;
  size_t anchors = 0, free = 0, active_triangles = 0;
  std::vector<double> tau_hat, w_r, w_s;  // per training example
  // The double-precision factor (the asset stores float32), for measuring the float32 accuracy.
  std::vector<uint32_t> factor64_col_ptr, factor64_row_index;
  std::vector<double> factor64_values;
};

// Fits the model. Throws tsk::Error (naming the manifest) when the examples cannot support the
// requested degrees or the torque range.
TorqueModel fit_model(const ExampleSet& set, const FitOptions& options, FitReport* report = nullptr);

}  // namespace tsk
