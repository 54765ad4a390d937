// Blend polynomials f(τ̂) (the paper §III–IV): least-squares fit and clamped evaluation.
#include "fit/blend_polynomial.h"

#include <gtest/gtest.h>

#include <string>

namespace tsk {
namespace {

double raw_poly(const std::vector<double>& c, double t) {
  double value = 0.0, power = 1.0;
  for (const double coefficient : c) {
    value += coefficient * power;
    power *= t;
  }
  return value;
}

TEST(BlendPolynomial, ReproducesExactCubic) {
  const std::vector<double> truth = {0.1, 0.8, -0.6, 0.5};
  std::vector<double> t, w;
  for (const double x : {0.0, 0.2, 0.4, 0.5, 0.6, 0.8, 1.0}) {
    t.push_back(x);
    w.push_back(raw_poly(truth, x));
  }
  const std::vector<double> c = fit_blend_polynomial(t, w, 3);
  ASSERT_EQ(c.size(), 4u);
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(c[d], truth[d], 1e-12) << "coefficient " << d;
}

TEST(BlendPolynomial, ExactWithMinimalDistinctTorquesAndRepeats) {
  // Three torque levels with repeated examples (several angles per torque) fit a quadratic exactly.
  const std::vector<double> truth = {0.05, 1.2, -0.3};
  std::vector<double> t, w;
  for (int repeat = 0; repeat < 4; ++repeat) {
    for (const double x : {0.0, 0.5, 1.0}) {
      t.push_back(x);
      w.push_back(raw_poly(truth, x));
    }
  }
  const std::vector<double> c = fit_blend_polynomial(t, w, 2);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(c[d], truth[d], 1e-12);
}

TEST(BlendPolynomial, LinearFitIsLeastSquares) {
  const std::vector<double> t = {0.0, 0.0, 0.5, 1.0, 1.0};
  const std::vector<double> w = {0.1, -0.1, 0.6, 0.9, 1.1};
  const std::vector<double> c = fit_blend_polynomial(t, w, 1);
  // Closed-form simple regression.
  double mt = 0, mw = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    mt += t[i] / t.size();
    mw += w[i] / t.size();
  }
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    sxy += (t[i] - mt) * (w[i] - mw);
    sxx += (t[i] - mt) * (t[i] - mt);
  }
  EXPECT_NEAR(c[1], sxy / sxx, 1e-14);
  EXPECT_NEAR(c[0], mw - sxy / sxx * mt, 1e-14);
}

TEST(BlendPolynomial, TooFewDistinctTorquesThrowsWithUsefulMessage) {
  const std::vector<double> t = {0.0, 0.0, 1.0, 1.0, 0.0};
  const std::vector<double> w = {0.0, 0.1, 0.9, 1.0, 0.05};
  try {
    fit_blend_polynomial(t, w, 2);
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("degree-2"), std::string::npos) << message;
    EXPECT_NE(message.find("at least 3 distinct torques"), std::string::npos) << message;
    EXPECT_NE(message.find("have 2"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(fit_blend_polynomial(t, w, 1));
  EXPECT_THROW(fit_blend_polynomial({}, {}, 1), Error);
}

TEST(BlendPolynomial, InvalidInputsThrow) {
  EXPECT_THROW(fit_blend_polynomial({0.0, 1.0}, {0.0}, 1), Error);
  EXPECT_THROW(fit_blend_polynomial({0.0, 1.0}, {0.0, 1.0}, -1), Error);
  EXPECT_THROW(fit_blend_polynomial({0.0, std::nan("")}, {0.0, 1.0}, 1), Error);
}

TEST(BlendPolynomial, EvaluationMatchesPolynomialInsideAndClampsOutside) {
  const std::vector<double> c = {0.1, 0.8, -0.6, 0.5};
  for (const double t : {0.0, 0.3, 0.7, 1.0}) EXPECT_NEAR(evaluate_blend_polynomial(c, t), raw_poly(c, t), 1e-15);
  EXPECT_EQ(evaluate_blend_polynomial({-0.2, 1.5}, 0.0), 0.0);  // -0.2 clamps to 0
  EXPECT_EQ(evaluate_blend_polynomial({-0.2, 1.5}, 1.0), 1.0);  // 1.3 clamps to 1
  EXPECT_EQ(evaluate_blend_polynomial({0.0, 1.0}, 2.0), 1.0);   // torque beyond the range
  EXPECT_EQ(evaluate_blend_polynomial({0.0, 1.0}, -1.0), 0.0);
}

}  // namespace
}  // namespace tsk
