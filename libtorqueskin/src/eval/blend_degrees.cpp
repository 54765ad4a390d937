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

TorqueModel with_channel_blend_degrees(const TorqueModel& fitted, const FitReport& report, const std::vector<size_t>& channels,
                                       int fr_degree, int fs_degree) {
  const size_t K = fitted.channels.size();
  if (report.channel_tau_hat.size() != K || report.channel_w_r.size() != K || report.channel_w_s.size() != K)
    throw Error(
        "with_channel_blend_degrees: the fit report holds no per-channel blend weights; pass the report of the several-channel fit "
        "that made the model");
  TorqueModel m = fitted;
  for (size_t k : channels) {
    if (k >= K) throw Error("with_channel_blend_degrees: channel " + std::to_string(k) + " of a model of " + std::to_string(K));
    TorqueChannel& c = m.channels[k];
    c.rotation_blend = fit_blend_polynomial(report.channel_tau_hat[k], report.channel_w_r[k], fr_degree);
    c.scale_blend = fit_blend_polynomial(report.channel_tau_hat[k], report.channel_w_s[k], fs_degree);
    for (auto& v : c.rotation_blend) v = static_cast<float>(v);
    for (auto& v : c.scale_blend) v = static_cast<float>(v);
  }
  return m;
}

}  // namespace tsk
