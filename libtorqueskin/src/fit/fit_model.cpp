// The fit, step by step (docs/design.md "Data flow of fit"): anchors from the LBS error → Poisson
// system and factor → per-triangle gradient samples → the predictors and per-example blend weights
// (lbs-relative and rest: both sets on every example, alternating, docs/method.md §10; paper: each set
// on its torque end, then the weights) → blend polynomials → the model. Each step is one function of
// fit/; this file only sequences them.
#include <torqueskin/fit.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fit/anchors.h"
#include "fit/blend_polynomial.h"
#include "fit/alternating_fit.h"
#include "fit/channel_fit.h"
#include "fit/example_blend_weights.h"
#include "model/deformation_gradient.h"
#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "fit/poisson.h"
#include "fit/polar.h"
#include "model/linear_gradient.h"
#include "fit/moving_joints.h"
#include "model/pose_features.h"
#include "fit/ridge_regression.h"
#include "fit/rotational_regression.h"
#include "fit/unskinned_shape.h"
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

// The training examples (indices into the set) and, as positions in `train`, those at either torque end.
struct TrainingSplit {
  std::vector<size_t> train;
  std::vector<size_t> at_min, at_max;
};

// Which examples train, and which of them fit the min and max predictors (all of them when torque-blind).
TrainingSplit split_training(const ExampleSet& set, const FitVariant& variant) {
  TrainingSplit split;
  std::vector<size_t>& train = split.train;
  train = variant.training;
  if (train.empty())
    for (size_t i = 0; i < set.examples.size(); ++i) train.push_back(i);
  const size_t nt = train.size();
  const double eps = 1e-9 * (set.torque_max - set.torque_min);
  for (size_t t = 0; t < nt; ++t) {
    const double tau = set.examples[train[t]].torque;
    if (variant.torque_blind || std::abs(tau - set.torque_min) <= eps) split.at_min.push_back(t);
    if (variant.torque_blind || std::abs(tau - set.torque_max) <= eps) split.at_max.push_back(t);
  }
  if (split.at_min.empty() || split.at_max.empty())
    throw Error(set.manifest.path + ": the training examples need at least one example at the minimum and one at the maximum torque");
  return split;
}

// The model's fields that come straight from the example set (mesh, skin, torque range, rest shape).
TorqueModel model_from_set(const ExampleSet& set, const FitOptions& opt) {
  TorqueModel model;
  model.formulation = opt.formulation;
  model.mesh_node = set.rig.node;
  model.skin = set.rig.skin;
  model.torque_node = set.torque_node;
  model.torque_unit = set.manifest.unit;
  model.torque_min = set.torque_min;
  model.torque_max = set.torque_max;
  if (set.several_channels())
    for (const TorqueChannelRange& c : set.channels) {
      TorqueChannel ch;
      ch.node = c.node;
      ch.unit = c.unit;
      ch.min = c.min;
      ch.max = c.max;
      model.channels.push_back(std::move(ch));
    }
  model.gltf_vertex_count = static_cast<uint32_t>(set.rig.vertex_count());
  model.weld_map = set.weld.weld_map;
  model.representative = set.weld.representative;
  model.triangles = set.triangles;
  model.rest_positions.resize(3 * set.rest.size());
  for (size_t v = 0; v < set.rest.size(); ++v)
    for (int c = 0; c < 3; ++c) model.rest_positions[3 * v + c] = to_float(set.rest[v][c]);
  return model;
}

// The fit uses the float-rounded rest shape the asset stores, so fit and run time see one mesh.
std::vector<Vec3> stored_rest_shape(const TorqueModel& model, size_t vertex_count) {
  std::vector<Vec3> rest(vertex_count);
  for (size_t v = 0; v < rest.size(); ++v)
    rest[v] = Vec3(model.rest_positions[3 * v], model.rest_positions[3 * v + 1], model.rest_positions[3 * v + 2]);
  return rest;
}

// Anchors: vertices that LBS already gets right (docs/method.md §8, change 1), the free region dilated.
std::vector<uint8_t> anchors_and_free_region(const ExampleSet& set, const std::vector<size_t>& train, const FitOptions& opt) {
  const size_t nv = set.weld.size();
  std::vector<double> lbs_error(nv, 0.0);
  for (size_t t : train)
    for (size_t v = 0; v < nv; ++v)
      lbs_error[v] = std::max(lbs_error[v], (set.examples[t].shape[v] - set.examples[t].lbs[v]).squaredNorm());
  std::vector<uint8_t> anchor = select_anchors(lbs_error, set.triangles, opt.anchor_threshold);
  if (opt.free_rings > 0) dilate_free_region(anchor, set.triangles, opt.free_rings);
  return anchor;
}

// The Poisson system on the free region, factored once; an all-anchored mesh has nothing to fit.
PoissonSystem free_region_system(const ExampleSet& set, const std::vector<Vec3>& rest, const std::vector<uint8_t>& anchor) {
  PoissonSystem sys = build_poisson_system(set.triangles, rest, anchor);
  if (sys.free_vertices.empty())
    throw Error(set.manifest.path + ": every vertex is within the anchor threshold of its LBS position in all examples, so there is " +
                "nothing to fit (the examples equal plain skinning); lower --anchor-threshold or check the example shapes");
  return sys;
}

// The asset stores the system's layout and its float32 factor; the report and diagnostics see its size and float64 factor.
void store_and_report_poisson_system(const PoissonSystem& sys, size_t nv, TorqueModel& model, FitReport* report,
                                     FitDiagnostics* diagnostics) {
  store_poisson_system(sys, model);
  if (report) {
    report->anchors = nv - sys.free_vertices.size();
    report->free = sys.free_vertices.size();
    report->active_triangles = sys.active_triangles.size();
  }
  if (diagnostics) diagnostics->factor64 = sys.factor;
}

// The joints whose pose drives the predictors, with their rest rotations rounded as the asset stores them.
void choose_feature_joints(const ExampleSet& set, TorqueModel& model) {
  model.feature_nodes = moving_joints(set);
  if (model.feature_nodes.empty())
    throw Error(set.manifest.path +
                ": no joint of the skin moves in the examples; the predictors need poses that differ from the rest pose");
  for (int j : model.feature_nodes) model.feature_rest_rotation.push_back(Quat(rotation_part(set.skeleton.rest_local[j])).normalized());
  // The asset stores the rest rotations as float32: use the rounded ones from here on.
  for (auto& q : model.feature_rest_rotation) {
    q = Quat(to_float(q.w()), to_float(q.x()), to_float(q.y()), to_float(q.z()));
  }
}

// Pose features of every training example, one row each: the regressors of every predictor.
MatX training_features(const ExampleSet& set, const std::vector<size_t>& train, const TorqueModel& model) {
  const size_t nt = train.size();
  const int F = model.feature_count();
  MatX X(nt, F);
  std::vector<double> x(F);
  for (size_t t = 0; t < nt; ++t) {
    pose_features(model.feature_nodes, model.feature_rest_rotation, set.examples[train[t]].local.data(), x.data());
    for (int f = 0; f < F; ++f) X(t, f) = x[f];
  }
  return X;
}

// The first feature column of `node`'s joint terms, or -1 where the joint is not a feature.
int feature_column(const TorqueModel& model, int node) {
  for (size_t j = 0; j < model.feature_nodes.size(); ++j)
    if (model.feature_nodes[j] == node) return TorqueModel::kTermsPerJoint * static_cast<int>(j);
  return -1;
}

// World rotations relative to rest, per training example and node (the paper formulation's frames).
std::vector<std::vector<Mat3>> frame_rotations(const ExampleSet& set, const std::vector<size_t>& train) {
  const size_t nt = train.size();
  std::vector<std::vector<Mat3>> frame_rotation;
  std::vector<Mat4> rest_world, world;
  compute_world(set.skeleton, set.skeleton.rest_local, rest_world);
  frame_rotation.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    compute_world(set.skeleton, set.examples[train[t]].local, world);
    frame_rotation[t].resize(world.size());
    for (size_t n = 0; n < world.size(); ++n) frame_rotation[t][n] = tsk::frame_rotation(world[n], rotation_part(rest_world[n]));
  }
  return frame_rotation;
}

// What every per-triangle step reads, and the model and samples it writes its triangle's slots of.
struct TriangleFit {
  const ExampleSet& set;
  const FitOptions& opt;
  const TrainingSplit& split;
  const MatX& X;
  const std::vector<Vec3>& rest;
  const std::vector<std::vector<Mat3>>& frame_rotation;
  const std::vector<std::vector<Vec3>>& unskinned;  // rest formulation: per training example, its un-skinned shape
  TorqueModel& model;
  std::vector<GradientSample>& samples;
  int F;
  size_t nt;
  // The lbs-relative and rest formulations fit both predictor sets on every example afterwards
  // (fit/alternating_fit.h); the per-triangle step then only computes the samples.
  bool all_examples;
};

// The triangle's inverse rest frame, stored as float32 and used rounded so fit and run time agree.
Mat3 store_rest_frame_inverse(const TriangleFit& c, size_t k, const Triangle& tri) {
  const Mat3 vinv = triangle_frame(c.rest[tri[0]], c.rest[tri[1]], c.rest[tri[2]]).inverse();
  Mat3 vinv_f;
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) {
      c.model.rest_frame_inverse[9 * k + 3 * col + r] = to_float(vinv(r, col));
      vinv_f(r, col) = c.model.rest_frame_inverse[9 * k + 3 * col + r];
    }
  return vinv_f;
}

// Per training example: the polar rotation of the triangle's deformation gradient (relative to LBS's in
// the lbs-relative formulation, of the un-skinned shape in the rest formulation) and, as the sample's
// scale/shear target, its stretch. Rest-linear splits the un-skinned gradient linearly instead
// (model/linear_gradient.h) and writes both targets here.
std::vector<Mat3> triangle_targets(const TriangleFit& c, size_t k, const Triangle& tri, const Mat3& vinv_f) {
  std::vector<Mat3> R(c.nt), S(c.nt);
  for (size_t t = 0; t < c.nt; ++t) {
    const Example& e = c.set.examples[c.split.train[t]];
    const std::vector<Vec3>& y = rest_space(c.opt.formulation) ? c.unskinned[t] : e.shape;
    Mat3 D = deformation_gradient(vinv_f, y[tri[0]], y[tri[1]], y[tri[2]]);
    if (c.opt.formulation == Formulation::LbsRelative) {
      const Mat3 Dl = deformation_gradient(vinv_f, e.lbs[tri[0]], e.lbs[tri[1]], e.lbs[tri[2]]);
      D = Dl.inverse() * D;  // E = D_lbs⁻¹ D: near identity, almost pose-independent
    }
    if (c.opt.formulation == Formulation::RestLinear) {  // both targets at once; R stays unused
      linear_split(D, c.samples[k * c.nt + t].r, c.samples[k * c.nt + t].s);
      continue;
    }
    polar_decompose(D, R[t], S[t]);
    c.samples[k * c.nt + t].s = pack_symmetric(S[t]);
  }
  return R;
}

// Ridge regression of target rows row0.. (0-2 rotation, 3-8 scale/shear) on feature columns `cols` over `subset`, into P.
void fit_rows(const TriangleFit& c, size_t k, const std::vector<size_t>& subset, const std::vector<int>& cols, int row0, int rows,
              float* P) {
  const int F = c.F;
  MatX Xs(subset.size(), cols.size()), Ys(subset.size(), rows);
  for (size_t a = 0; a < subset.size(); ++a) {
    for (size_t col = 0; col < cols.size(); ++col) Xs(a, col) = c.X(subset[a], cols[col]);
    const GradientSample& g = c.samples[k * c.nt + subset[a]];
    for (int r = 0; r < rows; ++r) Ys(a, r) = row0 + r < 3 ? g.r[row0 + r] : g.s[row0 + r - 3];
  }
  const MatX H = fit_ridge(Xs, Ys, c.opt.ridge, true);
  for (int r = 0; r < rows; ++r)
    for (size_t col = 0; col < cols.size(); ++col) P[(row0 + r) * F + cols[col]] = to_float(H(r, col));
}

// Lbs-relative and rest: rotation log targets; for the torque-blind variant every row ridge-regressed
// on every feature, per torque end (both ends: all examples).
void fit_lbs_relative_predictors(const TriangleFit& c, size_t k, const std::vector<Mat3>& R, float* pmin, float* pmax) {
  if (c.opt.formulation != Formulation::RestLinear)  // rest-linear's r is already the target (triangle_targets)
    for (size_t t = 0; t < c.nt; ++t) c.samples[k * c.nt + t].r = rotation_log(R[t]);
  if (c.all_examples) return;
  std::vector<int> all(c.F);
  for (int f = 0; f < c.F; ++f) all[f] = f;
  fit_rows(c, k, c.split.at_min, all, 0, 9, pmin);
  fit_rows(c, k, c.split.at_max, all, 0, 9, pmax);
}

// The rotation `R` expressed in the frame of node `pb` at training example t (the world when pb < 0).
Vec3 rotation_in_frame(const TriangleFit& c, size_t t, int pb, const Mat3& R) {
  return rotation_log((pb >= 0 ? c.frame_rotation[t][pb] : Mat3::Identity()).transpose() * R);
}

// Paper: the candidate joint (of the triangle's influences) whose rotational regression at minimum torque fits best.
int best_candidate_joint(const TriangleFit& c, const Triangle& tri, const std::vector<Mat3>& R) {
  const ExampleSet& set = c.set;
  std::vector<int> candidates;
  for (uint32_t v : tri)
    for (uint32_t i = set.rig.influence_offset[set.weld.representative[v]]; i < set.rig.influence_offset[set.weld.representative[v] + 1];
         ++i)
      candidates.push_back(set.rig.joints[set.rig.influence_joint[i]]);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  double best = 1e300;
  int best_b = candidates.front();
  for (int b : candidates) {
    const int pb = set.skeleton.parent[b];
    const int col = feature_column(c.model, b);
    std::vector<Vec3> theta, rho;
    for (size_t t : c.split.at_min) {
      theta.push_back(col >= 0 ? Vec3(c.X.row(t).segment<3>(col).transpose()) : Vec3::Zero());
      rho.push_back(rotation_in_frame(c, t, pb, R[t]));
    }
    const double res = fit_rotational_regression(theta, rho).residual;
    if (res < best) {
      best = res;
      best_b = b;
    }
  }
  return best_b;
}

// Paper: rotational regression on the best candidate joint b, in the frame of b's parent; scale/shear
// rows ridge-regressed on b's and its parent's terms. Returns the frame node (b's parent).
int fit_paper_predictors(const TriangleFit& c, size_t k, const Triangle& tri, const std::vector<Mat3>& R, float* pmin, float* pmax) {
  const int F = c.F;
  const int best_b = best_candidate_joint(c, tri, R);
  const int pb = c.set.skeleton.parent[best_b];
  for (size_t t = 0; t < c.nt; ++t) c.samples[k * c.nt + t].r = rotation_in_frame(c, t, pb, R[t]);
  const int col = feature_column(c.model, best_b);
  for (int end = 0; end < 2; ++end) {
    const std::vector<size_t>& subset = end == 0 ? c.split.at_min : c.split.at_max;
    float* P = end == 0 ? pmin : pmax;
    if (col >= 0) {
      std::vector<Vec3> theta, rho;
      for (size_t t : subset) {
        theta.push_back(c.X.row(t).segment<3>(col).transpose());
        rho.push_back(c.samples[k * c.nt + t].r);
      }
      const RotationalRegression rr = fit_rotational_regression(theta, rho);
      const Mat3 uW = rr.u * rr.W;
      for (int r = 0; r < 3; ++r)
        for (int cc = 0; cc < 3; ++cc) P[r * F + col + cc] = to_float(uW(r, cc));
    }
    std::vector<int> cols;
    for (int node : {best_b, pb})
      if (node >= 0 && feature_column(c.model, node) >= 0)
        for (int cc = 0; cc < 3; ++cc) cols.push_back(feature_column(c.model, node) + cc);
    cols.push_back(F - 1);
    fit_rows(c, k, subset, cols, 3, 6, P);
  }
  return pb;
}

// One active triangle: its rest frame, gradient samples and two predictors; returns its frame node (-1 for lbs-relative).
int fit_triangle(const TriangleFit& c, size_t k) {
  const Triangle& tri = c.set.triangles[c.model.active_triangles[k]];
  const Mat3 vinv_f = store_rest_frame_inverse(c, k, tri);
  const std::vector<Mat3> R = triangle_targets(c, k, tri, vinv_f);
  float* pmin = &c.model.predictor_min[9 * c.F * k];
  float* pmax = &c.model.predictor_max[9 * c.F * k];
  if (c.opt.formulation != Formulation::Paper) {
    fit_lbs_relative_predictors(c, k, R, pmin, pmax);
    return -1;
  }
  return fit_paper_predictors(c, k, tri, R, pmin, pmax);
}

// Per active triangle: gradient samples and the two predictors (all cores; per-triangle output), then
// the paper formulation's frame nodes in order of first use.
void fit_predictors(const TriangleFit& c, int threads) {
  const size_t na = c.model.active_triangles.size();
  c.model.rest_frame_inverse.resize(9 * na);
  c.model.predictor_min.assign(9 * c.F * na, 0.f);
  c.model.predictor_max.assign(9 * c.F * na, 0.f);
  c.samples.resize(na * c.nt);
  std::vector<int> tri_frame_node(na, -1);
  parallel_for(
      na, threads, [&](size_t k) { tri_frame_node[k] = fit_triangle(c, k); },
      [&](double f) {
        if (c.opt.progress) c.opt.progress("predictors", std::min(f, 1.0));
      });
  if (c.opt.formulation == Formulation::Paper) {
    for (size_t k = 0; k < na; ++k) {
      auto it = std::find(c.model.frame_nodes.begin(), c.model.frame_nodes.end(), tri_frame_node[k]);
      if (it == c.model.frame_nodes.end()) it = c.model.frame_nodes.insert(c.model.frame_nodes.end(), tri_frame_node[k]);
      c.model.triangle_frame.push_back(static_cast<uint16_t>(it - c.model.frame_nodes.begin()));
    }
  }
}

// The blend polynomials through the weights over normalised torque; errors name the manifest.
void fit_blend_polynomials(const ExampleSet& set, const FitOptions& opt, const std::vector<double>& tau_hat, const std::vector<double>& w_r,
                           const std::vector<double>& w_s, TorqueModel& model) {
  try {
    model.rotation_blend = fit_blend_polynomial(tau_hat, w_r, opt.fr_degree);
    model.scale_blend = fit_blend_polynomial(tau_hat, w_s, opt.fs_degree);
  } catch (const Error& e) {
    throw Error(set.manifest.path + ": " + e.what());
  }
}

// The asset stores the polynomial coefficients as float32.
void round_blend_polynomials(TorqueModel& model) {
  for (auto& c : model.rotation_blend) c = to_float(c);
  for (auto& c : model.scale_blend) c = to_float(c);
}

// Several channels (docs/method.md §13): the base and delta predictors with per-example, per-channel
// weights (fit/channel_fit.h), then each channel's blend polynomials.
void fit_several_channels(const ExampleSet& set, const FitOptions& opt, const MatX& X, const std::vector<GradientSample>& samples,
                          const std::vector<size_t>& train, int passes, int threads, TorqueModel& model, FitReport* report) {
  const size_t nt = train.size(), K = set.channels.size();
  MatX tau_hat(nt, K);
  for (size_t t = 0; t < nt; ++t)
    for (size_t k = 0; k < K; ++k) tau_hat(t, k) = set.tau_hat(train[t], k);
  ChannelFitResult fit;
  try {
    fit = fit_channels_alternating({X, samples, nt, tau_hat, passes}, opt, threads, model);
  } catch (const Error& e) {
    throw Error(set.manifest.path + ": " + e.what());
  }
  model.predictor_max.clear();
  for (size_t k = 0; k < K; ++k) {
    std::vector<double> tau(nt), w_r(nt), w_s(nt);
    for (size_t t = 0; t < nt; ++t) {
      tau[t] = tau_hat(t, k);
      w_r[t] = fit.w_r(t, k);
      w_s[t] = fit.w_s(t, k);
    }
    TorqueChannel& c = model.channels[k];
    try {
      c.rotation_blend = fit_blend_polynomial(tau, w_r, opt.fr_degree);
      c.scale_blend = fit_blend_polynomial(tau, w_s, opt.fs_degree);
    } catch (const Error& e) {
      throw Error(set.manifest.path + ": channel '" + set.channels[k].name + "': " + e.what());
    }
    for (auto& v : c.rotation_blend) v = to_float(v);
    for (auto& v : c.scale_blend) v = to_float(v);
    if (report) {
      report->channel_tau_hat.push_back(tau);
      report->channel_w_r.push_back(w_r);
      report->channel_w_s.push_back(w_s);
    }
    if (report && k == 0) {
      report->tau_hat = tau;
      report->w_r = w_r;
      report->w_s = w_s;
    }
  }
  if (report) {
    report->objective = fit.objective;
    if (!fit.converged)
      report->warnings.push_back(set.manifest.path + ": the several-channel fit stopped after " + std::to_string(fit.objective.size()) +
                                 " iterations still improving by more than " + std::to_string(kAlternatingTolerance * 100) +
                                 "% per iteration; the result is the best iterate");
  }
}

}  // namespace

TorqueModel fit_model(const ExampleSet& set, const FitOptions& opt, FitReport* report) { return fit_model(set, opt, FitVariant{}, report); }

TorqueModel fit_model(const ExampleSet& set, const FitOptions& opt, const FitVariant& variant, FitReport* report,
                      FitDiagnostics* diagnostics) {
  const int threads = resolve_threads(opt.threads);
  if (set.several_channels() && opt.formulation != Formulation::RestLinear)
    throw Error(set.manifest.path + ": /torques: formulation " + formulation_name(opt.formulation) +
                " does not combine several torque channels; fit with --formulation rest-linear (what auto picks for several channels)");
  if (set.several_channels() && variant.torque_blind)
    throw Error(set.manifest.path + ": /torques: the torque-blind comparison is not available for several torque channels");
  StageTimer timer{report, opt};
  const TrainingSplit split = split_training(set, variant);
  const std::vector<size_t>& train = split.train;
  const size_t nt = train.size();
  TorqueModel model = model_from_set(set, opt);
  const std::vector<Vec3> rest = stored_rest_shape(model, set.rest.size());

  // 1. Anchors: vertices that LBS already gets right (docs/method.md §8, change 1).
  const std::vector<uint8_t> anchor = anchors_and_free_region(set, train, opt);
  timer.done("anchors");

  // 2. The Poisson system on the free region, factored once.
  const PoissonSystem sys = free_region_system(set, rest, anchor);
  store_and_report_poisson_system(sys, set.weld.size(), model, report, diagnostics);
  timer.done("factorization");

  // 3. Pose features of every training example (and the paper formulation's frames).
  choose_feature_joints(set, model);
  const MatX X = training_features(set, train, model);
  std::vector<std::vector<Mat3>> frame_rotation;
  if (opt.formulation == Formulation::Paper) frame_rotation = frame_rotations(set, train);
  std::vector<std::vector<Vec3>> unskinned;
  if (rest_space(opt.formulation)) {
    const std::vector<Mat3> rest_inverse = rest_skinning_inverse(set);
    for (size_t t : train) unskinned.push_back(unskinned_shape(set, set.examples[t], rest, rest_inverse));
  }

  // 4. Per active triangle: gradient samples and the two predictors.
  std::vector<GradientSample> samples;
  const bool all_examples = opt.formulation != Formulation::Paper && !variant.torque_blind;
  const TriangleFit per_triangle{set, opt,         split, X, rest, frame_rotation, unskinned, model, samples, model.feature_count(),
                                 nt,  all_examples};
  fit_predictors(per_triangle, threads);
  timer.done("predictors");

  // 5. Per-example blend weights w_r, w_s (the paper Fig. 2), then the blend polynomials.
  std::vector<double> tau_hat(nt), w_r(nt, 0.0), w_s(nt, 0.0);
  for (size_t t = 0; t < nt; ++t) tau_hat[t] = set.tau_hat(train[t]);
  if (set.several_channels()) {
    const int passes = variant.max_alternating_passes > 0 ? variant.max_alternating_passes : kAlternatingMaxIterations;
    fit_several_channels(set, opt, X, samples, train, passes, threads, model, report);
    timer.done("channel fit");
    timer.done("polynomials");
    return model;
  }
  if (all_examples) {
    const int passes = variant.max_alternating_passes > 0 ? variant.max_alternating_passes : kAlternatingMaxIterations;
    AlternatingFitResult alt;
    try {
      alt = fit_predictors_alternating({X, samples, nt, tau_hat, split.at_min, split.at_max, passes}, opt, threads, model);
    } catch (const Error& e) {
      throw Error(set.manifest.path + ": " + e.what());
    }
    w_r = alt.w_r;
    w_s = alt.w_s;
    if (report) {
      report->objective = alt.objective;
      if (!alt.converged)
        report->warnings.push_back(set.manifest.path + ": the alternating fit of predictors and weights stopped after " +
                                   std::to_string(alt.objective.size()) + " iterations still improving by more than " +
                                   std::to_string(kAlternatingTolerance * 100) + "% per iteration; the result is the best iterate");
    }
    timer.done("alternating fit");
    fit_blend_polynomials(set, opt, tau_hat, w_r, w_s, model);
  } else if (!variant.torque_blind) {
    fit_example_blend_weights(model, X, samples, nt, threads, opt, w_r, w_s);
    timer.done("weights");
    fit_blend_polynomials(set, opt, tau_hat, w_r, w_s, model);
  } else {
    model.rotation_blend = {0.0};
    model.scale_blend = {0.0};
    timer.done("weights");
  }
  round_blend_polynomials(model);
  timer.done("polynomials");
  if (report) {
    report->tau_hat = tau_hat;
    report->w_r = w_r;
    report->w_s = w_s;
  }
  return model;
}

}  // namespace tsk
