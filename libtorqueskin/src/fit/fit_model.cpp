// The fit, step by step (docs/design.md "Data flow of fit"): anchors from the LBS error → Poisson
// system and factor → per-triangle gradient samples → min/max predictors → per-example blend weights
// → blend polynomials → the model. Each step is one function of fit/; this file only sequences them.
#include <torqueskin/fit.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fit/anchors.h"
#include "fit/blend_polynomial.h"
#include "fit/blend_weights.h"
#include "model/deformation_gradient.h"
#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "fit/poisson.h"
#include "fit/polar.h"
#include "fit/moving_joints.h"
#include "model/pose_features.h"
#include "fit/ridge_regression.h"
#include "fit/rotational_regression.h"
#include "model/predictor.h"
#include "util/parallel.h"

namespace tsk {


namespace {

using Clock = std::chrono::steady_clock;

struct StageTimer {
  FitReport* report;
  const FitOptions& options;
  Clock::time_point start = Clock::now();
  void done(const char* stage) {
    const auto now = Clock::now();
    if (report) report->stage_seconds.emplace_back(stage, std::chrono::duration<double>(now - start).count());
    if (options.progress) options.progress(stage, 1.0);
    start = now;
  }
};

float to_float(double v) { return static_cast<float>(v); }

constexpr double kWeightLow = -1.0, kWeightHigh = 2.0;

// Per active triangle and training example: the regression target (axis-angle rotation, scale/shear).
struct GradientSample {
  Vec3 r;
  Vec6 s;
};

}  // namespace

TorqueModel fit_model(const ExampleSet& set, const FitOptions& opt, FitReport* report) { return fit_model(set, opt, FitVariant{}, report); }

TorqueModel fit_model(const ExampleSet& set, const FitOptions& opt, const FitVariant& variant, FitReport* report, FitDiagnostics* diagnostics) {
  const int threads = resolve_threads(opt.threads);
  StageTimer timer{report, opt};
  std::vector<size_t> train = variant.training;
  if (train.empty())
    for (size_t i = 0; i < set.examples.size(); ++i) train.push_back(i);
  const size_t nt = train.size();
  const double eps = 1e-9 * (set.torque_max - set.torque_min);
  std::vector<size_t> at_min, at_max;  // positions in `train`
  for (size_t t = 0; t < nt; ++t) {
    const double tau = set.examples[train[t]].torque;
    if (variant.torque_blind || std::abs(tau - set.torque_min) <= eps) at_min.push_back(t);
    if (variant.torque_blind || std::abs(tau - set.torque_max) <= eps) at_max.push_back(t);
  }
  if (at_min.empty() || at_max.empty())
    throw Error(set.manifest.path + ": the training examples need at least one example at the minimum and one at the maximum torque");

  TorqueModel model;
  model.formulation = opt.formulation;
  model.mesh_node = set.rig.node;
  model.skin = set.rig.skin;
  model.torque_node = set.torque_node;
  model.torque_unit = set.manifest.unit;
  model.torque_min = set.torque_min;
  model.torque_max = set.torque_max;
  model.gltf_vertex_count = static_cast<uint32_t>(set.rig.vertex_count());
  model.weld_map = set.weld.weld_map;
  model.representative = set.weld.representative;
  model.triangles = set.triangles;
  model.rest_positions.resize(3 * set.rest.size());
  for (size_t v = 0; v < set.rest.size(); ++v)
    for (int c = 0; c < 3; ++c) model.rest_positions[3 * v + c] = to_float(set.rest[v][c]);
  // The fit uses the float-rounded rest shape the asset stores, so fit and run time see one mesh.
  std::vector<Vec3> rest(set.rest.size());
  for (size_t v = 0; v < rest.size(); ++v)
    rest[v] = Vec3(model.rest_positions[3 * v], model.rest_positions[3 * v + 1], model.rest_positions[3 * v + 2]);

  // 1. Anchors: vertices that LBS already gets right (docs/method.md §8, change 1).
  const size_t nv = set.weld.size();
  std::vector<double> lbs_error(nv, 0.0);
  for (size_t t : train)
    for (size_t v = 0; v < nv; ++v) lbs_error[v] = std::max(lbs_error[v], (set.examples[t].shape[v] - set.examples[t].lbs[v]).squaredNorm());
  std::vector<uint8_t> anchor = select_anchors(lbs_error, set.triangles, opt.anchor_threshold);
  if (opt.free_rings > 0) dilate_free_region(anchor, set.triangles, opt.free_rings);
  timer.done("anchors");

  // 2. The Poisson system on the free region, factored once.
  PoissonSystem sys = build_poisson_system(set.triangles, rest, anchor);
  if (sys.free_vertices.empty())
    throw Error(set.manifest.path + ": every vertex is within the anchor threshold of its LBS position in all examples, so there is " +
                "nothing to fit (the examples equal plain skinning); lower --anchor-threshold or check the example shapes");
  const CholeskyFactor<float> f32 = to_float_factor(sys.factor);
  model.free_vertices = sys.free_vertices;
  model.active_triangles = sys.active_triangles;
  model.area.resize(sys.area.size());
  for (size_t k = 0; k < sys.area.size(); ++k) model.area[k] = to_float(sys.area[k]);
  model.incidence_offset = sys.incidence_offset;
  model.incidence_triangle = sys.incidence_triangle;
  model.incidence_corner = sys.incidence_corner;
  model.factor_n = f32.n;
  model.factor_perm = f32.perm;
  model.factor_col_ptr = f32.col_ptr;
  model.factor_row_index = f32.row_index;
  model.factor_values = f32.values;
  if (report) {
    report->anchors = nv - sys.free_vertices.size();
    report->free = sys.free_vertices.size();
    report->active_triangles = sys.active_triangles.size();
  }
  if (diagnostics) {
    diagnostics->factor64_col_ptr = sys.factor.col_ptr;
    diagnostics->factor64_row_index = sys.factor.row_index;
    diagnostics->factor64_values = sys.factor.values;
  }
  timer.done("factorization");

  // 3. Pose features of every training example.
  model.feature_nodes = moving_joints(set);
  if (model.feature_nodes.empty())
    throw Error(set.manifest.path + ": no joint of the skin moves in the examples; the predictors need poses that differ from the rest pose");
  for (int j : model.feature_nodes) model.feature_rest_rotation.push_back(Quat(rotation_part(set.skeleton.rest_local[j])).normalized());
  // The asset stores the rest rotations as float32: use the rounded ones from here on.
  for (auto& q : model.feature_rest_rotation) {
    q = Quat(to_float(q.w()), to_float(q.x()), to_float(q.y()), to_float(q.z()));
  }
  const int F = model.feature_count();
  MatX X(nt, F);
  {
    std::vector<double> x(F);
    for (size_t t = 0; t < nt; ++t) {
      pose_features(model.feature_nodes, model.feature_rest_rotation, set.examples[train[t]].local.data(), x.data());
      for (int f = 0; f < F; ++f) X(t, f) = x[f];
    }
  }
  auto feature_column = [&](int node) {
    for (size_t j = 0; j < model.feature_nodes.size(); ++j)
      if (model.feature_nodes[j] == node) return TorqueModel::kTermsPerJoint * static_cast<int>(j);
    return -1;
  };

  // World rotations relative to rest, per training example and node (the paper formulation's frames).
  std::vector<std::vector<Mat3>> frame_rotation;
  if (opt.formulation == Formulation::Paper) {
    std::vector<Mat4> rest_world, world;
    compute_world(set.skeleton, set.skeleton.rest_local, rest_world);
    frame_rotation.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      compute_world(set.skeleton, set.examples[train[t]].local, world);
      frame_rotation[t].resize(world.size());
      for (size_t n = 0; n < world.size(); ++n) frame_rotation[t][n] = rotation_part(world[n]) * rotation_part(rest_world[n]).transpose();
    }
  }

  // 4. Per active triangle: gradient samples and the two predictors (all cores; per-triangle output).
  const size_t na = sys.active_triangles.size();
  model.rest_frame_inverse.resize(9 * na);
  model.predictor_min.assign(9 * F * na, 0.f);
  model.predictor_max.assign(9 * F * na, 0.f);
  std::vector<GradientSample> samples(na * nt);
  std::vector<int> tri_frame_node(na, -1);
  parallel_for(na, threads, [&](size_t k) {
    const Triangle& tri = set.triangles[sys.active_triangles[k]];
    const Mat3 vinv = triangle_frame(rest[tri[0]], rest[tri[1]], rest[tri[2]]).inverse();
    Mat3 vinv_f;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) {
        model.rest_frame_inverse[9 * k + 3 * c + r] = to_float(vinv(r, c));
        vinv_f(r, c) = model.rest_frame_inverse[9 * k + 3 * c + r];
      }
    std::vector<Mat3> R(nt), S(nt);
    for (size_t t = 0; t < nt; ++t) {
      const Example& e = set.examples[train[t]];
      Mat3 D = deformation_gradient(vinv_f, e.shape[tri[0]], e.shape[tri[1]], e.shape[tri[2]]);
      if (opt.formulation == Formulation::LbsRelative) {
        const Mat3 Dl = deformation_gradient(vinv_f, e.lbs[tri[0]], e.lbs[tri[1]], e.lbs[tri[2]]);
        D = Dl.inverse() * D;  // E = D_lbs⁻¹ D: near identity, almost pose-independent
      }
      polar_decompose(D, R[t], S[t]);
      samples[k * nt + t].s = pack_symmetric(S[t]);
    }
    float* pmin = &model.predictor_min[9 * F * k];
    float* pmax = &model.predictor_max[9 * F * k];
    auto fit_rows = [&](const std::vector<size_t>& subset, const std::vector<int>& cols, int row0, int rows, float* P) {
      MatX Xs(subset.size(), cols.size()), Ys(subset.size(), rows);
      for (size_t a = 0; a < subset.size(); ++a) {
        for (size_t c = 0; c < cols.size(); ++c) Xs(a, c) = X(subset[a], cols[c]);
        const GradientSample& g = samples[k * nt + subset[a]];
        for (int r = 0; r < rows; ++r) Ys(a, r) = row0 + r < 3 ? g.r[row0 + r] : g.s[row0 + r - 3];
      }
      const MatX H = fit_ridge(Xs, Ys, opt.ridge, true);
      for (int r = 0; r < rows; ++r)
        for (size_t c = 0; c < cols.size(); ++c) P[(row0 + r) * F + cols[c]] = to_float(H(r, c));
    };
    if (opt.formulation == Formulation::LbsRelative) {
      for (size_t t = 0; t < nt; ++t) samples[k * nt + t].r = rotation_log(R[t]);
      std::vector<int> all(F);
      for (int f = 0; f < F; ++f) all[f] = f;
      fit_rows(at_min, all, 0, 9, pmin);
      fit_rows(at_max, all, 0, 9, pmax);
      return;
    }
    // Paper: rotational regression on the best candidate joint b, in the frame of b's parent.
    std::vector<int> candidates;
    for (uint32_t v : tri)
      for (uint32_t i = set.rig.influence_offset[set.weld.representative[v]]; i < set.rig.influence_offset[set.weld.representative[v] + 1]; ++i)
        candidates.push_back(set.rig.joints[set.rig.influence_joint[i]]);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    double best = 1e300;
    int best_b = candidates.front();
    for (int b : candidates) {
      const int pb = set.skeleton.parent[b];
      const int col = feature_column(b);
      std::vector<Vec3> theta, rho;
      for (size_t t : at_min) {
        theta.push_back(col >= 0 ? Vec3(X.row(t).segment<3>(col).transpose()) : Vec3::Zero());
        rho.push_back(rotation_log((pb >= 0 ? frame_rotation[t][pb] : Mat3::Identity()).transpose() * R[t]));
      }
      const double res = fit_rotational_regression(theta, rho).residual;
      if (res < best) {
        best = res;
        best_b = b;
      }
    }
    const int pb = set.skeleton.parent[best_b];
    tri_frame_node[k] = pb;
    for (size_t t = 0; t < nt; ++t) samples[k * nt + t].r = rotation_log((pb >= 0 ? frame_rotation[t][pb] : Mat3::Identity()).transpose() * R[t]);
    const int col = feature_column(best_b);
    for (int end = 0; end < 2; ++end) {
      const std::vector<size_t>& subset = end == 0 ? at_min : at_max;
      float* P = end == 0 ? pmin : pmax;
      if (col >= 0) {
        std::vector<Vec3> theta, rho;
        for (size_t t : subset) {
          theta.push_back(X.row(t).segment<3>(col).transpose());
          rho.push_back(samples[k * nt + t].r);
        }
        const RotationalRegression rr = fit_rotational_regression(theta, rho);
        const Mat3 uW = rr.u * rr.W;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) P[r * F + col + c] = to_float(uW(r, c));
      }
      std::vector<int> cols;
      for (int node : {best_b, pb})
        if (node >= 0 && feature_column(node) >= 0)
          for (int c = 0; c < 3; ++c) cols.push_back(feature_column(node) + c);
      cols.push_back(F - 1);
      fit_rows(subset, cols, 3, 6, P);
    }
  }, [&](double f) {
    if (opt.progress) opt.progress("predictors", std::min(f, 1.0));
  });
  if (opt.formulation == Formulation::Paper) {
    for (size_t k = 0; k < na; ++k) {
      auto it = std::find(model.frame_nodes.begin(), model.frame_nodes.end(), tri_frame_node[k]);
      if (it == model.frame_nodes.end()) it = model.frame_nodes.insert(model.frame_nodes.end(), tri_frame_node[k]);
      model.triangle_frame.push_back(static_cast<uint16_t>(it - model.frame_nodes.begin()));
    }
  }
  timer.done("predictors");

  // 5. Per-example blend weights w_r, w_s (the paper Fig. 2), then the blend polynomials.
  std::vector<double> tau_hat(nt), w_r(nt, 0.0), w_s(nt, 0.0);
  for (size_t t = 0; t < nt; ++t) tau_hat[t] = set.tau_hat(train[t]);
  if (!variant.torque_blind) {
    std::vector<double> area(na);
    for (size_t k = 0; k < na; ++k) area[k] = model.area[k];
    parallel_for(nt, threads, [&](size_t t) {
      std::vector<Quat> qmin(na), qmax(na), qi(na);
      std::vector<Vec6> smin(na), smax(na), si(na);
      const VecX x = X.row(t).transpose();
      for (size_t k = 0; k < na; ++k) {
        Eigen::Matrix<double, 9, 1> ymin, ymax;
        apply_predictor(&model.predictor_min[9 * F * k], x.data(), F, ymin.data());
        apply_predictor(&model.predictor_max[9 * F * k], x.data(), F, ymax.data());
        qmin[k] = quat_exp(ymin.head<3>());
        qmax[k] = quat_exp(ymax.head<3>());
        smin[k] = ymin.tail<6>();
        smax[k] = ymax.tail<6>();
        qi[k] = quat_exp(samples[k * nt + t].r);
        si[k] = samples[k * nt + t].s;
      }
      // Where the min and max predictions nearly agree a weight is barely determined and can run off to
      // huge values that would wreck the polynomial fit; the run-time blend clamps to [0, 1] anyway,
      // so weights are kept within [kWeightLow, kWeightHigh].
      w_r[t] = std::clamp(fit_rotation_blend_weight(qmin, qmax, qi, area), kWeightLow, kWeightHigh);
      w_s[t] = std::clamp(fit_scale_blend_weight(smin, smax, si, area), kWeightLow, kWeightHigh);
    }, [&](double f) {
      if (opt.progress) opt.progress("weights", std::min(f, 1.0));
    });
    timer.done("weights");
    try {
      model.rotation_blend = fit_blend_polynomial(tau_hat, w_r, opt.fr_degree);
      model.scale_blend = fit_blend_polynomial(tau_hat, w_s, opt.fs_degree);
    } catch (const Error& e) {
      throw Error(set.manifest.path + ": " + e.what());
    }
  } else {
    model.rotation_blend = {0.0};
    model.scale_blend = {0.0};
    timer.done("weights");
  }
  for (auto& c : model.rotation_blend) c = to_float(c);
  for (auto& c : model.scale_blend) c = to_float(c);
  timer.done("polynomials");
  if (report) {
    report->tau_hat = tau_hat;
    report->w_r = w_r;
    report->w_s = w_s;
  }
  return model;
}

}  // namespace tsk
