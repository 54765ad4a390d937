// `--formulation auto` (docs/method.md §11): lbs-relative, rest or rest-linear, chosen by
// leave-one-angle-out cross-validation on the training examples only. Which one generalises depends on how the examples
// were made (dual-quaternion or simulated skin favours lbs-relative; sculpted or blendshape-driven
// corrective shapes favour rest), which a user cannot be expected to know, so the data decides.
#include <torqueskin/eval.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "fit/fit_internal.h"

namespace tsk {

namespace {

constexpr double kPi = 3.14159265358979323846;

// True when the training examples reach both ends of the torque range (the fit needs them).
bool spans_torque_range(const ExampleSet& set, const std::vector<size_t>& training) {
  bool lo = false, hi = false;
  for (size_t i : training) {
    lo = lo || set.tau_hat(i) <= 1e-9;
    hi = hi || set.tau_hat(i) >= 1.0 - 1e-9;
  }
  return lo && hi;
}

}  // namespace

FormulationChoice choose_formulation(const ExampleSet& set, const FitOptions& options, const std::vector<Formulation>& candidates) {
  FormulationChoice choice;
  choice.chosen = candidates.empty() ? Formulation::LbsRelative : candidates.front();
  if (candidates.size() < 2) return choice;
  std::vector<size_t> all(set.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<AngleGroup> groups = merge_angle_groups(torque_joint_angle_groups(set, all), kFormulationChoiceMaxFolds);
  if (groups.size() < 2) {
    choice.notes.push_back(set.manifest.path + ": the examples have only one torque-joint angle, so leave-one-angle-out cannot compare " +
                           "the formulations; using " + formulation_name(choice.chosen) + " (pass --formulation to choose)");
    return choice;
  }
  FitOptions opt = options;
  opt.progress = nullptr;
  choice.cv_error.assign(candidates.size(), 0.0);
  double lbs_total = 0.0;
  for (const AngleGroup& g : groups) {
    std::vector<size_t> training;
    for (size_t i : all)
      if (!std::binary_search(g.examples.begin(), g.examples.end(), i)) training.push_back(i);
    if (!spans_torque_range(set, training)) {
      char angle[32];
      std::snprintf(angle, sizeof angle, "%.1f", g.angle * 180.0 / kPi);
      choice.notes.push_back(std::string("fold at ") + angle +
                             " degrees skipped: without it no training example sits at the minimum or maximum torque");
      continue;
    }
    FitVariant variant;
    variant.training = training;
    variant.max_alternating_passes = kFormulationChoicePasses;
    for (size_t c = 0; c < candidates.size(); ++c) {
      opt.formulation = candidates[c];
      const TorqueModel m = fit_model(set, opt, variant, nullptr);
      choice.cv_error[c] +=
          mean_gltf_vertex_error(model_squared_errors(m, set, set, g.examples), set.weld.weld_map, false) * g.examples.size();
    }
    std::vector<std::vector<double>> lbs;
    for (size_t i : g.examples) {
      std::vector<double> sq(set.weld.size());
      for (size_t v = 0; v < sq.size(); ++v) sq[v] = (set.examples[i].lbs[v] - set.examples[i].shape[v]).squaredNorm();
      lbs.push_back(std::move(sq));
    }
    lbs_total += mean_gltf_vertex_error(lbs, set.weld.weld_map, false) * g.examples.size();
    ++choice.folds;
  }
  if (choice.folds == 0) {
    choice.notes.push_back(set.manifest.path + ": every leave-one-angle-out fold would leave no training example at one end of the " +
                           "torque range; using " + formulation_name(choice.chosen) + " (pass --formulation to choose)");
    choice.cv_error.clear();
    return choice;
  }
  size_t best = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (lbs_total > 0.0) choice.cv_error[c] /= lbs_total;
    if (choice.cv_error[c] < choice.cv_error[best]) best = c;
  }
  choice.chosen = candidates[best];
  choice.candidates = candidates;
  return choice;
}

}  // namespace tsk
