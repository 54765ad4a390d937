// Ridge-regularised linear predictors (Wang et al. 2007 §4.2; docs/method.md §8).
#include "fit/ridge_regression.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <random>

namespace tsk {
namespace {

MatX random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatX M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i) M(i) = u(rng);
  return M;
}

// Features with a constant-1 bias column last, as the predictors build them.
MatX with_bias(const MatX& features) {
  MatX X(features.rows(), features.cols() + 1);
  X << features, MatX::Ones(features.rows(), 1);
  return X;
}

TEST(Ridge, ZeroRidgeIsOrdinaryLeastSquares) {
  std::mt19937 rng(1);
  const MatX X = with_bias(random_matrix(rng, 20, 6));
  const MatX Y = random_matrix(rng, 20, 6);
  const MatX H = fit_ridge(X, Y, 0.0);
  ASSERT_EQ(H.rows(), 6);
  ASSERT_EQ(H.cols(), 7);
  const MatX ols = (X.transpose() * X).ldlt().solve(X.transpose() * Y).transpose();
  EXPECT_LT((H - ols).norm(), 1e-12);
}

TEST(Ridge, RecoversExactLinearMapWithoutRidge) {
  std::mt19937 rng(2);
  const MatX X = with_bias(random_matrix(rng, 10, 4));
  const MatX H_true = random_matrix(rng, 3, 5);
  const MatX H = fit_ridge(X, X * H_true.transpose(), 0.0);
  EXPECT_LT((H - H_true).norm(), 1e-12);
}

TEST(Ridge, SatisfiesRegularisedNormalEquations) {
  std::mt19937 rng(3);
  const MatX X = with_bias(random_matrix(rng, 12, 6));
  const MatX Y = random_matrix(rng, 12, 6);
  const double relative = 1e-2;
  for (const bool bias_free : {true, false}) {
    const MatX H = fit_ridge(X, Y, relative, bias_free);
    const double lambda = relative * (X.transpose() * X).trace() / 7.0;
    VecX p = VecX::Ones(7);
    if (bias_free) p(6) = 0.0;
    const MatX lhs = (X.transpose() * X + lambda * MatX(p.asDiagonal())) * H.transpose();
    EXPECT_LT((lhs - X.transpose() * Y).norm(), 1e-10) << "bias_free " << bias_free;
  }
}

TEST(Ridge, BiasIsNotPenalised) {
  // With a huge ridge, the penalised weights vanish; an unpenalised bias becomes the mean target,
  // a penalised one shrinks towards 0 as well.
  std::mt19937 rng(4);
  const MatX X = with_bias(random_matrix(rng, 15, 3));
  MatX Y = random_matrix(rng, 15, 2);
  Y.array() += 5.0;
  const Eigen::RowVectorXd mean = Y.colwise().mean();
  const MatX H = fit_ridge(X, Y, 1e8, true);
  EXPECT_LT(H.leftCols(3).norm(), 1e-6);
  EXPECT_LT((H.col(3).transpose() - mean).norm(), 1e-6);
  const MatX H_all = fit_ridge(X, Y, 1e8, false);
  EXPECT_LT(H_all.norm(), 1e-6);
}

TEST(Ridge, FewerExamplesThanFeatures) {
  // Six examples (one torque level) against ten features: unique thanks to the ridge.
  std::mt19937 rng(5);
  const MatX X = with_bias(random_matrix(rng, 6, 9));
  const MatX Y = random_matrix(rng, 6, 6);
  const MatX H = fit_ridge(X, Y, 1e-2);
  ASSERT_EQ(H.rows(), 6);
  ASSERT_EQ(H.cols(), 10);
  EXPECT_TRUE(H.allFinite());
  const double lambda = 1e-2 * X.squaredNorm() / 10.0;
  VecX p = VecX::Ones(10);
  p(9) = 0.0;
  const MatX lhs = (X.transpose() * X + lambda * MatX(p.asDiagonal())) * H.transpose();
  EXPECT_LT((lhs - X.transpose() * Y).norm(), 1e-10);
  // The fit is close to the targets but, being regularised, not an interpolation.
  const double misfit = (X * H.transpose() - Y).norm();
  EXPECT_GT(misfit, 1e-6);
  EXPECT_LT(misfit, Y.norm());
}

TEST(Ridge, InvalidInputsThrow) {
  const MatX X = MatX::Ones(3, 2);
  EXPECT_THROW(fit_ridge(X, MatX::Ones(4, 1), 0.01), Error);
  EXPECT_THROW(fit_ridge(X, MatX::Ones(3, 1), -1.0), Error);
  EXPECT_THROW(fit_ridge(MatX(3, 0), MatX::Ones(3, 1), 0.01), Error);
  MatX bad = X;
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_ridge(bad, MatX::Ones(3, 1), 0.01), Error);
}

}  // namespace
}  // namespace tsk
