#include "fit/example_blend_weights.h"

#include <algorithm>

#include "fit/blend_weights.h"
#include "model/predictor.h"
#include "model/rotation.h"
#include "util/parallel.h"

namespace tsk {

namespace {

// The min and max predictions of every active triangle at features x, as rotations and scale/shear.
struct Predictions {
  std::vector<Quat> qmin, qmax;
  std::vector<Vec6> smin, smax;
};

void predict_all(const TorqueModel& model, const VecX& x, Predictions& p) {
  const size_t na = model.active_triangles.size();
  const int F = model.feature_count();
  p.qmin.resize(na);
  p.qmax.resize(na);
  p.smin.resize(na);
  p.smax.resize(na);
  for (size_t k = 0; k < na; ++k) {
    Eigen::Matrix<double, 9, 1> ymin, ymax;
    apply_predictor(&model.predictor_min[9 * F * k], x.data(), F, ymin.data());
    apply_predictor(&model.predictor_max[9 * F * k], x.data(), F, ymax.data());
    p.qmin[k] = quat_exp(ymin.head<3>());
    p.qmax[k] = quat_exp(ymax.head<3>());
    p.smin[k] = ymin.tail<6>();
    p.smax[k] = ymax.tail<6>();
  }
}

}  // namespace

void fit_example_blend_weights(const TorqueModel& model, const MatX& X, const std::vector<GradientSample>& samples, size_t nt, int threads,
                               const FitOptions& opt, std::vector<double>& w_r, std::vector<double>& w_s) {
  const size_t na = model.active_triangles.size();
  std::vector<double> area(na);
  for (size_t k = 0; k < na; ++k) area[k] = model.area[k];
  parallel_for(
      nt, threads,
      [&](size_t t) {
        Predictions p;
        predict_all(model, X.row(t).transpose(), p);
        std::vector<Quat> qi(na);
        std::vector<Vec6> si(na);
        for (size_t k = 0; k < na; ++k) {
          qi[k] = quat_exp(samples[k * nt + t].r);
          si[k] = samples[k * nt + t].s;
        }
        w_r[t] = std::clamp(fit_rotation_blend_weight(p.qmin, p.qmax, qi, area), kBlendWeightLow, kBlendWeightHigh);
        w_s[t] = std::clamp(fit_scale_blend_weight(p.smin, p.smax, si, area), kBlendWeightLow, kBlendWeightHigh);
      },
      [&](double f) {
        if (opt.progress) opt.progress("weights", std::min(f, 1.0));
      });
}

double blend_objective(const TorqueModel& model, const MatX& X, const std::vector<GradientSample>& samples, size_t nt, int threads,
                       const std::vector<double>& w_r, const std::vector<double>& w_s) {
  const size_t na = model.active_triangles.size();
  std::vector<double> per_example(nt, 0.0);
  parallel_for(nt, threads, [&](size_t t) {
    Predictions p;
    predict_all(model, X.row(t).transpose(), p);
    double total = 0.0;
    for (size_t k = 0; k < na; ++k) {
      const GradientSample& g = samples[k * nt + t];
      const double angle = quat_angle(slerp_shortest(p.qmin[k], p.qmax[k], w_r[t]), quat_exp(g.r));
      const Vec6 s = (1.0 - w_s[t]) * p.smin[k] + w_s[t] * p.smax[k];
      total += model.area[k] * (angle * angle + (s - g.s).squaredNorm());
    }
    per_example[t] = total;
  });
  double sum = 0.0;  // summed in example order: deterministic whatever the thread count
  for (double v : per_example) sum += v;
  return sum;
}

}  // namespace tsk
