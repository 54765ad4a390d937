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
  std::vector<Vec6> rmin, rmax;  // rest-linear: the rotation rows as they are, zero-padded to 6 (same objective)
};

Vec6 padded(const Vec3& r) {
  Vec6 v = Vec6::Zero();
  v.head<3>() = r;
  return v;
}

void predict_all(const TorqueModel& model, const VecX& x, Predictions& p) {
  const size_t na = model.active_triangles.size();
  const int F = model.feature_count();
  p.qmin.resize(na);
  p.qmax.resize(na);
  p.smin.resize(na);
  p.smax.resize(na);
  const bool linear = model.formulation == Formulation::RestLinear;
  p.rmin.resize(linear ? na : 0);
  p.rmax.resize(linear ? na : 0);
  for (size_t k = 0; k < na; ++k) {
    Eigen::Matrix<double, 9, 1> ymin, ymax;
    apply_predictor(&model.predictor_min[9 * F * k], x.data(), F, ymin.data());
    apply_predictor(&model.predictor_max[9 * F * k], x.data(), F, ymax.data());
    p.qmin[k] = quat_exp(ymin.head<3>());
    p.qmax[k] = quat_exp(ymax.head<3>());
    p.smin[k] = ymin.tail<6>();
    p.smax[k] = ymax.tail<6>();
    if (linear) {
      p.rmin[k] = padded(ymin.head<3>());
      p.rmax[k] = padded(ymax.head<3>());
    }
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
        // Rest-linear blends the rotation rows linearly at run time, so its weight is the linear fit.
        double wr = 0.0;
        if (model.formulation == Formulation::RestLinear) {
          std::vector<Vec6> ri(na);
          for (size_t k = 0; k < na; ++k) ri[k] = padded(samples[k * nt + t].r);
          wr = fit_scale_blend_weight(p.rmin, p.rmax, ri, area);
        } else {
          wr = fit_rotation_blend_weight(p.qmin, p.qmax, qi, area);
        }
        w_r[t] = std::clamp(wr, kBlendWeightLow, kBlendWeightHigh);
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
      const Vec6 s = (1.0 - w_s[t]) * p.smin[k] + w_s[t] * p.smax[k];
      double rot2;  // the rotation rows' squared error, blended as run time blends them
      if (model.formulation == Formulation::RestLinear) {
        rot2 = ((1.0 - w_r[t]) * p.rmin[k] + w_r[t] * p.rmax[k] - padded(g.r)).squaredNorm();
      } else {
        const double angle = quat_angle(slerp_shortest(p.qmin[k], p.qmax[k], w_r[t]), quat_exp(g.r));
        rot2 = angle * angle;
      }
      total += model.area[k] * (rot2 + (s - g.s).squaredNorm());
    }
    per_example[t] = total;
  });
  double sum = 0.0;  // summed in example order: deterministic whatever the thread count
  for (double v : per_example) sum += v;
  return sum;
}

}  // namespace tsk
