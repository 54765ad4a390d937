#include "formulation_option.h"

#include <torqueskin/eval.h>

#include <chrono>
#include <cstdio>

#include "log.h"

namespace tsk::cli {

Formulation resolve_formulation(const GlobalArgs& global, const ExampleSet& set, const FitOptions& options, const std::string& value) {
  if (value != "auto") return formulation_named(value);
  if (set.several_channels()) {
    log_line(global, "formulation auto: " + std::to_string(set.channels.size()) +
                         " torque channels -> rest-linear (the formulation whose rows combine across channels)");
    return Formulation::RestLinear;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const FormulationChoice c = choose_formulation(set, options);
  for (const std::string& note : c.notes) warn("formulation auto: " + note);
  if (c.candidates.empty()) return c.chosen;
  std::string line = "formulation auto: leave-one-angle-out over " + std::to_string(c.folds) + " folds, held-out MSE/LBS";
  char buf[64];
  for (size_t i = 0; i < c.candidates.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %s %.4g", formulation_name(c.candidates[i]), c.cv_error[i]);
    line += (i ? "," : "") + std::string(buf);
  }
  std::snprintf(buf, sizeof buf, " (%.2f s)", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  log_line(global, line + " -> " + formulation_name(c.chosen) + buf);
  return c.chosen;
}

}  // namespace tsk::cli
