// Ridge-regularised linear predictors (Wang, Pulli & Popović 2007 §4.2 fit scale/shear linearly in
// the pose; docs/method.md §8: with ~6 examples per torque against 7–10 features the ridge is essential).
#include "fit/ridge_regression.h"

#include <Eigen/QR>
#include <cmath>
#include <string>

namespace tsk {

MatX fit_ridge(const MatX& X, const MatX& Y, double ridge_relative, bool unpenalised_bias) {
  const Eigen::Index n = X.rows();
  const Eigen::Index F = X.cols();
  if (F == 0) throw Error("fit_ridge: the feature matrix has no columns; pass at least one feature per example.");
  if (Y.rows() != n) {
    throw Error("fit_ridge: the feature matrix has " + std::to_string(n) + " rows (examples) but the target matrix has " +
                std::to_string(Y.rows()) + "; pass one row of each per example.");
  }
  if (!(ridge_relative >= 0.0) || !std::isfinite(ridge_relative)) {
    throw Error("fit_ridge: the relative ridge must be a finite number >= 0 (got " + std::to_string(ridge_relative) + "); use about 1e-2.");
  }
  if (!X.allFinite() || !Y.allFinite()) {
    throw Error("fit_ridge: the features or targets contain NaN or infinity; check the examples they came from.");
  }
  // λ relative to the mean squared feature column norm, so the setting does not depend on units.
  const double lambda = ridge_relative * X.squaredNorm() / static_cast<double>(F);
  // Solve the augmented least-squares system [X; √λ P] Hᵀ = [Y; 0] by QR rather than forming the
  // normal equations: it keeps λ = 0 an exact ordinary least-squares fit and avoids squaring the
  // condition number. The complete orthogonal decomposition returns the minimum-norm solution when the
  // system is rank deficient (λ = 0 with fewer examples than features).
  const Eigen::Index penalised = unpenalised_bias ? F - 1 : F;
  MatX A = MatX::Zero(n + penalised, F);
  MatX B = MatX::Zero(n + penalised, Y.cols());
  A.topRows(n) = X;
  B.topRows(n) = Y;
  const double root = std::sqrt(lambda);
  for (Eigen::Index j = 0; j < penalised; ++j) A(n + j, j) = root;
  const Eigen::CompleteOrthogonalDecomposition<MatX> cod(A);
  return cod.solve(B).transpose();
}

}  // namespace tsk
