// The all-examples fit (docs/method.md §10): the predictor pair's closed form, the pinned blend
// polynomials, the alternating loop on a sample, and the leave-one-angle-out formulation choice.
#include <gtest/gtest.h>
#include <torqueskin/eval.h>
#include <torqueskin/fit.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fit/alternating_fit.h"
#include "fit/blend_polynomial.h"
#include "fit/fit_internal.h"
#include "fit/predictor_pair.h"

namespace {

using namespace tsk;

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const ExampleSet& leg() {
  static const ExampleSet set = load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/leg/manifest.json");
  return set;
}

// Targets made exactly as the model y = A x + w B x: the unregularised pair recovers A and A + B.
TEST(PredictorPair, RecoversAnExactBlend) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const int n = 40, F = 7, rows = 9;
  MatX X(n, F), A(rows, F), B(rows, F);
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) {
    for (int f = 0; f + 1 < F; ++f) X(i, f) = g(rng);
    X(i, F - 1) = 1.0;
    w[i] = (i % 5) / 4.0;
  }
  for (int i = 0; i < A.size(); ++i) A.data()[i] = g(rng);
  for (int i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  MatX Y(n, rows);
  for (int i = 0; i < n; ++i) Y.row(i) = (A * X.row(i).transpose() + w[i] * B * X.row(i).transpose()).transpose();
  const PredictorPairOperator op = predictor_pair_operator(X, w, 0.0);
  std::vector<float> pmin(rows * F), pmax(rows * F);
  apply_predictor_pair(op, Y, 0, pmin.data(), pmax.data());
  for (int r = 0; r < rows; ++r)
    for (int f = 0; f < F; ++f) {
      EXPECT_NEAR(pmin[r * F + f], A(r, f), 1e-5);
      EXPECT_NEAR(pmax[r * F + f], A(r, f) + B(r, f), 1e-5);
    }
  // A ridge shrinks the non-constant coefficients: the fit no longer reproduces them exactly.
  const PredictorPairOperator ridged = predictor_pair_operator(X, w, 1.0);
  apply_predictor_pair(ridged, Y, 0, pmin.data(), pmax.data());
  double moved = 0.0;
  for (int r = 0; r < rows; ++r) moved += std::abs(pmin[r * F] - A(r, 0));
  EXPECT_GT(moved, 1e-3);
}

TEST(PinnedBlendPolynomial, PinsTheEndsAndFitsBetween) {
  const std::vector<double> t = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  std::vector<double> w;
  for (double x : t) w.push_back(x + x * (1 - x) * (0.5 - 0.8 * x));  // a pinned cubic
  const std::vector<double> c = fit_pinned_blend_polynomial(t, w, 3);
  ASSERT_EQ(c.size(), 4u);
  auto f = [&](double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); };
  EXPECT_NEAR(f(0.0), 0.0, 1e-12);
  EXPECT_NEAR(f(1.0), 1.0, 1e-12);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(f(t[i]), w[i], 1e-12);
  // Degree 1 is f(t) = t whatever the weights.
  const std::vector<double> lin = fit_pinned_blend_polynomial(t, std::vector<double>(t.size(), 0.3), 1);
  EXPECT_EQ(lin, (std::vector<double>{0.0, 1.0}));
  EXPECT_THROW(fit_pinned_blend_polynomial({0.0, 1.0}, {0.0, 1.0}, 3), Error);  // needs four distinct torques
}

// On a sample the loop converges, keeps its best iterate, and fits its training examples better than
// the torque-blind predictor (one set on all examples: the model with B = 0).
TEST(AlternatingFit, ConvergesAndBeatsTheTorqueBlindFitInSample) {
  const ExampleSet& set = leg();
  FitOptions opt;
  FitReport report;
  const TorqueModel model = fit_model(set, opt, &report);
  ASSERT_FALSE(report.objective.empty());
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  double best = report.objective.front();
  for (double o : report.objective) best = std::min(best, o);
  EXPECT_LE(best, report.objective.front());
  EXPECT_LT(report.objective.size(), 8u) << "did not converge";
  std::vector<size_t> all(set.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  FitVariant blind;
  blind.torque_blind = true;
  const TorqueModel blind_model = fit_model(set, opt, blind, nullptr);
  auto mean = [&](const TorqueModel& m) {
    double s = 0.0;
    size_t n = 0;
    for (const auto& row : model_squared_errors(m, set, set, all))
      for (double v : row) s += v, ++n;
    return s / static_cast<double>(n);
  };
  EXPECT_LT(mean(model), 0.8 * mean(blind_model));
}

// Degenerate targets (a NaN gradient sample, as a hostile example can give): a clear error, never a
// model built from no finite pass (the fuzzer found the loop keeping nothing and reading on).
TEST(AlternatingFit, NonFiniteTargetsAreAnErrorNotAnEmptyModel) {
  TorqueModel model;
  model.feature_nodes = {0};
  model.feature_rest_rotation = {Quat::Identity()};
  model.active_triangles = {0, 1};
  model.area = {1.f, 1.f};
  const int F = model.feature_count();
  const size_t nt = 4;
  MatX X = MatX::Zero(nt, F);
  for (size_t t = 0; t < nt; ++t) {
    X(t, 0) = 0.1 * t;
    X(t, F - 1) = 1.0;
  }
  std::vector<GradientSample> samples(2 * nt, GradientSample{Vec3::Zero(), Vec6(1, 1, 1, 0, 0, 0)});
  samples[1].r = Vec3(std::nan(""), 0, 0);
  const std::vector<double> tau = {0.0, 1.0, 0.0, 1.0};
  const std::vector<size_t> at_min = {0, 2}, at_max = {1, 3};
  FitOptions opt;
  opt.threads = 1;
  EXPECT_THROW(fit_predictors_alternating({X, samples, nt, tau, at_min, at_max}, opt, 1, model), Error);
}

// Leave-one-angle-out: with one torque-joint angle there is nothing to compare (the first candidate,
// with a note); with several, one fold per angle group and the lower error wins.
TEST(FormulationChoice, NeedsTwoAnglesAndPicksTheLowerError) {
  const std::string dir = std::string(TSK_SOURCE_DIR) + "/samples/leg";
  nlohmann::json m = nlohmann::json::parse(read_text(dir + "/manifest.json"));
  const ExampleSet& full = leg();
  const double first_angle = torque_joint_angle(full, 0);
  nlohmann::json kept = nlohmann::json::array();
  for (size_t i = 0; i < full.examples.size(); ++i)
    if (std::abs(torque_joint_angle(full, i) - first_angle) < 1e-6) kept.push_back(m["examples"][i]);
  ASSERT_GE(kept.size(), 2u);
  m["examples"] = kept;
  const FileReader reader = [&](const std::string& uri) { return read_text(dir + "/" + uri); };
  const ExampleSet one_angle = load_example_set_from_memory(m.dump(), "one_angle.json", reader);
  FitOptions opt;
  const FormulationChoice single = choose_formulation(one_angle, opt, {Formulation::LbsRelative, Formulation::Paper});
  EXPECT_EQ(single.chosen, Formulation::LbsRelative);
  EXPECT_TRUE(single.candidates.empty());
  ASSERT_EQ(single.notes.size(), 1u);
  EXPECT_NE(single.notes[0].find("one torque-joint angle"), std::string::npos) << single.notes[0];

  std::vector<size_t> all(full.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const size_t groups = torque_joint_angle_groups(full, all).size();
  const FormulationChoice c = choose_formulation(full, opt, {Formulation::Paper, Formulation::LbsRelative});
  ASSERT_EQ(c.cv_error.size(), 2u);
  EXPECT_EQ(c.folds, std::min(kFormulationChoiceMaxFolds, groups));
  for (double e : c.cv_error) EXPECT_GT(e, 0.0);
  EXPECT_EQ(c.chosen, c.cv_error[0] < c.cv_error[1] ? Formulation::Paper : Formulation::LbsRelative);
}

}  // namespace
