#include "eval/blend_degrees.h"

#include "fit/blend_polynomial.h"

namespace tsk {

TorqueModel with_blend_degrees(const TorqueModel& fitted, const FitReport& report, int fr_degree, int fs_degree) {
  if (report.tau_hat.empty() || report.w_r.size() != report.tau_hat.size() || report.w_s.size() != report.tau_hat.size())
    throw Error("with_blend_degrees: the fit report holds no per-example blend weights; pass the report of the fit that made the model");
  TorqueModel m = fitted;
  m.rotation_blend = fit_blend_polynomial(report.tau_hat, report.w_r, fr_degree);
  m.scale_blend = fit_blend_polynomial(report.tau_hat, report.w_s, fs_degree);
  // The same rounding as fit_model: the asset stores float32 coefficients.
  for (auto& c : m.rotation_blend) c = static_cast<float>(c);
  for (auto& c : m.scale_blend) c = static_cast<float>(c);
  return m;
}

}  // namespace tsk
