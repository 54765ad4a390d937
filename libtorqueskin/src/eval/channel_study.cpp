#include "eval/channel_study.h"

#include <torqueskin/evaluate.h>

#include <algorithm>

#include "eval/heldout_rig.h"
#include "fit/example_set.h"
#include "fit/pose_space_baseline.h"
#include "model/blend_polynomial.h"

namespace tsk {

namespace {

double squared_distance_sum(const std::vector<Vec3>& y, const std::vector<Vec3>& truth) {
  double s = 0.0;
  for (size_t v = 0; v < y.size(); ++v) s += (y[v] - truth[v]).squaredNorm();
  return s;
}

}  // namespace

ChannelStudy run_channel_study(const ExampleSet& set, const ExampleSet* heldout, const FitOptions& options) {
  if (heldout) check_heldout_rig(set, *heldout);
  const ExampleSet& test = heldout ? *heldout : set;
  if (heldout) check_heldout_channels(set, *heldout);
  FitOptions opt = options;
  opt.progress = nullptr;
  ChannelStudy out;
  const TorqueModel model = fit_model(set, opt);
  std::vector<size_t> training(set.examples.size());
  for (size_t i = 0; i < training.size(); ++i) training[i] = i;
  const PoseSpaceBaseline psd = fit_pose_space_baseline(set, training, opt.ridge, opt.threads);
  Evaluator ev(model, set.rig, set.skeleton);
  const size_t K = set.channels.size(), nw = set.weld.size();
  std::vector<float> pos(3 * set.rig.vertex_count());
  std::vector<double> torques(K), tau_hat(K);
  std::vector<Vec3> y;
  double model_sum = 0.0, psd_sum = 0.0, lbs_sum = 0.0;
  for (const Example& e : test.examples) {
    for (size_t k = 0; k < K; ++k) {
      torques[k] = e.torques[k];
      tau_hat[k] = normalized_torque(e.torques[k], set.channels[k].min, set.channels[k].max);
    }
    ev.evaluate(e.local.data(), torques.data(), K, pos.data(), nullptr);
    model_sum += squared_distance_sum(ev.welded_positions(), e.shape);
    evaluate_pose_space_baseline(psd, set, e.local, tau_hat.data(), y);
    psd_sum += squared_distance_sum(y, e.shape);
    lbs_sum += squared_distance_sum(e.lbs, e.shape);
  }
  const double n = static_cast<double>(test.examples.size() * nw);
  out.test_examples = test.examples.size();
  out.training_examples = set.examples.size();
  out.lbs_mse = lbs_sum / n;
  out.model_mse = model_sum / n;
  out.correctives_mse = psd_sum / n;
  out.active_triangles = model.active_triangles.size();
  // Separability: each channel alone at its maximum against all at their minimum, at every test pose.
  for (size_t k = 0; k < K; ++k) {
    ChannelSeparation s;
    s.name = set.channels[k].name;
    s.triangles = model.channels[k].triangles.size();
    std::vector<uint8_t> touched(nw, 0);
    for (uint32_t t : model.channels[k].triangles)
      for (uint32_t v : model.triangles[model.active_triangles[t]]) touched[v] = 1;
    for (const Example& e : test.examples) {
      torques_at(model, 0.0, torques.data());
      ev.evaluate(e.local.data(), torques.data(), K, pos.data(), nullptr);
      const std::vector<Vec3> base = ev.welded_positions();
      torques[k] = model.channels[k].max;
      ev.evaluate(e.local.data(), torques.data(), K, pos.data(), nullptr);
      const std::vector<Vec3>& loaded = ev.welded_positions();
      for (size_t v = 0; v < nw; ++v) {
        const double d = (loaded[v] - base[v]).norm();
        s.peak = std::max(s.peak, d);
        if (!touched[v]) s.outside = std::max(s.outside, d);
      }
    }
    out.separation.push_back(s);
  }
  return out;
}

}  // namespace tsk
