// Rotational regression (Wang, Pulli & Popović 2007, §4.1), solved in closed form (docs/method.md §8).
//
// With M = Σ ρ_i θ_iᵀ and T = Σ‖θ_i‖², the objective is u²T − 2u·tr(WᵀM) + Σ‖ρ_i‖². For fixed W the
// best u is tr(WᵀM)/T, leaving −tr(WᵀM)²/T: maximise |tr(WᵀM)| over W ∈ SO(3). The maximum of
// tr(WᵀA) over rotations is σ1 + σ2 + sign(det A)·σ3 (Procrustes with the det fix), so the best of
// A = M and A = −M is the one with det A >= 0: W = Procrustes(sign(det M)·M), and u < 0 when det M < 0.
#include "fit/rotational_regression.h"

#include <Eigen/SVD>
#include <string>

namespace tsk {

namespace {

// Nearest rotation to A (orthogonal Procrustes with the reflection removed).
Mat3 nearest_rotation(const Mat3& A) {
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

}  // namespace

RotationalRegression fit_rotational_regression(const std::vector<Vec3>& theta, const std::vector<Vec3>& rho) {
  if (theta.size() != rho.size()) {
    throw Error("fit_rotational_regression: got " + std::to_string(theta.size()) + " joint rotations but " + std::to_string(rho.size()) +
                " triangle rotations; pass one of each per example.");
  }
  RotationalRegression result;
  double theta_sq = 0.0;
  Mat3 M = Mat3::Zero();
  for (size_t i = 0; i < theta.size(); ++i) {
    theta_sq += theta[i].squaredNorm();
    M += rho[i] * theta[i].transpose();
  }
  if (theta_sq > 0.0) {
    const Eigen::JacobiSVD<Mat3> svd(M);
    const Vec3& sigma = svd.singularValues();
    // When σ3 is negligible (θ in a plane or along one axis, e.g. a hinge) both signs fit equally
    // well; prefer u >= 0 there so that noise in det M does not flip the solution.
    const bool negative = M.determinant() < 0.0 && sigma(2) > 1e-12 * sigma(0);
    result.W = nearest_rotation(negative ? Mat3(-M) : M);
    result.u = (result.W.transpose() * M).trace() / theta_sq;
  }
  for (size_t i = 0; i < theta.size(); ++i) {
    result.residual += (result.u * result.W * theta[i] - rho[i]).squaredNorm();
  }
  return result;
}

}  // namespace tsk
