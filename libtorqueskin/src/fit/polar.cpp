// Polar decomposition D = R·S (docs/method.md §2): the split every example gradient goes through before
// the rotation and the scale/shear parts are regressed.
#include "fit/polar.h"

#include <Eigen/SVD>

namespace tsk {

void polar_decompose(const Mat3& D, Mat3& R, Mat3& S) {
  const Eigen::JacobiSVD<Mat3> svd(D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  Vec3 sigma = svd.singularValues();
  if ((U * V.transpose()).determinant() < 0.0) {
    // Negating the smallest singular pair keeps UΣVᵀ == D while making UVᵀ a proper rotation.
    U.col(2) = -U.col(2);
    sigma(2) = -sigma(2);
  }
  R = U * V.transpose();
  const Mat3 S_raw = V * sigma.asDiagonal() * V.transpose();
  S = 0.5 * (S_raw + S_raw.transpose());  // exactly symmetric despite rounding (separate matrix: no aliasing)
}

}  // namespace tsk
