// Rotational regression ρ = u·W·θ (Wang et al. 2007 §4.1), closed form of docs/method.md §8.
#include "fit/rotational_regression.h"
#include "model/rotation.h"

#include <gtest/gtest.h>

#include <random>

namespace tsk {
namespace {

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

double objective(const Mat3& W, double u, const std::vector<Vec3>& theta, const std::vector<Vec3>& rho) {
  double total = 0.0;
  for (size_t i = 0; i < theta.size(); ++i) total += (u * W * theta[i] - rho[i]).squaredNorm();
  return total;
}

void expect_recovers(double u_true, unsigned seed) {
  std::mt19937 rng(seed);
  const Mat3 W_true = rotation_exp(random_vec(rng, 1.5));
  std::vector<Vec3> theta, rho;
  for (int i = 0; i < 6; ++i) {
    theta.push_back(random_vec(rng, 1.0));
    rho.push_back(u_true * W_true * theta.back());
  }
  const RotationalRegression fit = fit_rotational_regression(theta, rho);
  EXPECT_NEAR(fit.u, u_true, 1e-12) << "u_true " << u_true;
  EXPECT_LT((fit.W - W_true).norm(), 1e-12) << "u_true " << u_true;
  EXPECT_NEAR(fit.W.determinant(), 1.0, 1e-12);
  EXPECT_LT(fit.residual, 1e-20);
}

TEST(RotationalRegression, RecoversPositiveU) {
  expect_recovers(0.7, 1);
  expect_recovers(1.0, 2);
  expect_recovers(2.3, 3);
}

TEST(RotationalRegression, RecoversNegativeU) {
  // u·W with u < 0 is not u'·W' for any u' > 0 and rotation W' (−W has det −1): the sign of u must
  // come from det M.
  expect_recovers(-0.6, 4);
  expect_recovers(-1.8, 5);
}

TEST(RotationalRegression, HingeJointFitsExactly) {
  // θ along one axis (a hinge): M has rank 1, many W fit; the fit must still be exact, with u >= 0.
  std::mt19937 rng(6);
  const Vec3 axis = Vec3(0.2, 1.0, -0.3).normalized();
  const Mat3 W_true = rotation_exp(Vec3(0.4, -0.9, 0.2));
  std::vector<Vec3> theta, rho;
  for (const double a : {-0.8, -0.3, 0.2, 0.5, 1.1}) {
    theta.push_back(a * axis);
    rho.push_back(0.9 * W_true * theta.back());
  }
  const RotationalRegression fit = fit_rotational_regression(theta, rho);
  EXPECT_NEAR(fit.u, 0.9, 1e-12);
  EXPECT_LT(fit.residual, 1e-20);
  EXPECT_LT((fit.W * axis - W_true * axis).norm(), 1e-12);
}

TEST(RotationalRegression, NoisyFitIsOptimal) {
  std::mt19937 rng(7);
  std::vector<Vec3> theta, rho;
  const Mat3 W_true = rotation_exp(Vec3(-0.5, 0.3, 1.0));
  for (int i = 0; i < 8; ++i) {
    theta.push_back(random_vec(rng, 1.0));
    rho.push_back(-1.2 * W_true * theta.back() + random_vec(rng, 0.2));
  }
  const RotationalRegression fit = fit_rotational_regression(theta, rho);
  EXPECT_NEAR(fit.residual, objective(fit.W, fit.u, theta, rho), 1e-12);
  EXPECT_LT(fit.u, 0.0);
  // No perturbation of W (on SO(3)) or u does better: the closed form is the global minimiser.
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 W = fit.W * rotation_exp(random_vec(rng, trial < 100 ? 0.05 : 3.0));
    const double u = fit.u + std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    EXPECT_GE(objective(W, u, theta, rho), fit.residual);
    EXPECT_GE(objective(W, -u, theta, rho), fit.residual);
  }
}

TEST(RotationalRegression, StillJointGivesIdentityAndZero) {
  const std::vector<Vec3> theta(4, Vec3::Zero());
  const std::vector<Vec3> rho = {Vec3(0.1, 0, 0), Vec3(0, 0.2, 0), Vec3(0, 0, 0.3), Vec3::Zero()};
  const RotationalRegression fit = fit_rotational_regression(theta, rho);
  EXPECT_EQ(fit.W, Mat3::Identity());
  EXPECT_EQ(fit.u, 0.0);
  EXPECT_NEAR(fit.residual, 0.14, 1e-15);
}

TEST(RotationalRegression, MismatchedLengthsThrow) { EXPECT_THROW(fit_rotational_regression({Vec3::Zero()}, {}), Error); }

}  // namespace
}  // namespace tsk
