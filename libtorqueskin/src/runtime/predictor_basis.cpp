#include "runtime/predictor_basis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace tsk {

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The basis V (F × r, its columns the basis vectors) and the coefficients C = A·V.
PredictorBasis make_basis(const Eigen::MatrixXd& V, const RowMat& C, size_t triangles, double max_error) {
  const int F = static_cast<int>(V.rows()), r = static_cast<int>(V.cols());
  PredictorBasis b;
  b.features = F;
  b.rank = r;
  b.basis.resize(static_cast<size_t>(F) * r);
  for (int e = 0; e < r; ++e)
    for (int f = 0; f < F; ++f) b.basis[static_cast<size_t>(e) * F + f] = V(f, e);
  b.coefficients.resize(triangles * 9 * r);
  for (size_t k = 0; k < triangles; ++k)
    for (int e = 0; e < r; ++e)
      for (int row = 0; row < 9; ++row) b.coefficients[(k * r + e) * 9 + row] = C(9 * k + row, e);
  b.max_reconstruction_error = max_error;
  return b;
}

// The matrices as they are: V = I, C = A.
PredictorBasis identity_basis(const RowMat& A, size_t triangles, int F) {
  return make_basis(Eigen::MatrixXd::Identity(F, F), A, triangles, 0.0);
}

}  // namespace

PredictorBasis derive_predictor_basis(const std::vector<float>& P, size_t triangles, int F) {
  const Eigen::Index rows = static_cast<Eigen::Index>(9 * triangles);
  RowMat A(rows, F);  // every predictor row of the set, one per matrix row
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int f = 0; f < F; ++f) A(i, f) = P[static_cast<size_t>(i) * F + f];
  const double scale = rows ? A.cwiseAbs().maxCoeff() : 0.0;
  // Nothing to gain (or nothing trustworthy: non-finite entries): the matrices as they are.
  if (rows == 0 || !(scale > 0.0) || !std::isfinite(scale) || F <= 1) return identity_basis(A, triangles, F);

  const Eigen::MatrixXd G = A.transpose() * A;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);  // ascending eigenvalues
  const double top = eig.eigenvalues()(F - 1);
  // Singular values above 1e-6 of the largest are signal; float32 rounding sits near 1e-8.
  int r = 0;
  while (r < F && eig.eigenvalues()(F - 1 - r) > 1e-12 * top) ++r;
  // A few tries above the estimate, then the identity basis (a full-rank set gains nothing).
  for (const int first = r = std::max(r, 1); r < F && r < first + 3; ++r) {
    const Eigen::MatrixXd V = eig.eigenvectors().rightCols(r).rowwise().reverse();  // largest first
    const RowMat C = A * V;
    const double err = (A - C * V.transpose()).cwiseAbs().maxCoeff() / scale;
    if (!(err <= PredictorBasis::kTolerance)) continue;  // NaN fails too
    return make_basis(V, C, triangles, err);
  }
  return identity_basis(A, triangles, F);
}

}  // namespace tsk
