#include "fit/predictor_pair.h"

#include <Eigen/QR>
#include <cmath>
#include <string>

namespace tsk {

PredictorPairOperator predictor_pair_operator(const MatX& X, const std::vector<double>& w, double ridge) {
  const Eigen::Index n = X.rows(), F = X.cols();
  if (F == 0 || static_cast<size_t>(n) != w.size())
    throw Error("predictor_pair_operator: got " + std::to_string(n) + " feature rows and " + std::to_string(w.size()) +
                " weights; pass one of each per training example");
  if (!(ridge >= 0.0) || !std::isfinite(ridge))
    throw Error("predictor_pair_operator: the relative ridge must be a finite number >= 0 (got " + std::to_string(ridge) + ")");
  MatX Z(n, 2 * F);
  for (Eigen::Index i = 0; i < n; ++i) {
    Z.row(i).head(F) = X.row(i);
    Z.row(i).tail(F) = w[i] * X.row(i);
  }
  if (!Z.allFinite()) throw Error("predictor_pair_operator: the features or weights contain NaN or infinity");
  // The augmented system [Z; √λ P] c = [y; 0] by a complete orthogonal decomposition (as fit_ridge):
  // no squared condition number, and the minimum-norm solution where the weights do not vary.
  const double lambda = ridge * X.squaredNorm() / static_cast<double>(F);
  const Eigen::Index penalised = 2 * (F - 1);
  MatX A = MatX::Zero(n + penalised, 2 * F);
  A.topRows(n) = Z;
  const double root = std::sqrt(lambda);
  for (Eigen::Index j = 0, row = n; j < 2 * F; ++j)
    if (j != F - 1 && j != 2 * F - 1) A(row++, j) = root;
  MatX rhs = MatX::Zero(n + penalised, n);
  rhs.topRows(n).setIdentity();
  PredictorPairOperator op;
  op.features = static_cast<int>(F);
  op.G = Eigen::CompleteOrthogonalDecomposition<MatX>(A).solve(rhs);
  return op;
}

void apply_predictor_pair(const PredictorPairOperator& op, const MatX& Y, int row0, float* pmin, float* pmax) {
  const int F = op.features;
  const MatX C = op.G * Y;  // 2F × rows
  for (Eigen::Index r = 0; r < Y.cols(); ++r)
    for (int f = 0; f < F; ++f) {
      const double a = C(f, r), b = C(F + f, r);
      pmin[(row0 + r) * F + f] = static_cast<float>(a);
      pmax[(row0 + r) * F + f] = static_cast<float>(a + b);
    }
}

}  // namespace tsk
