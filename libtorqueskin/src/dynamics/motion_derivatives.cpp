#include "dynamics/motion_derivatives.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace tsk::dynamics {

void derivative_window(size_t k, size_t n, int half_width, size_t& first, size_t& size) {
  const size_t h = static_cast<size_t>(std::max(half_width, 1));
  size = std::min(2 * h + 1, n);
  const size_t centred = k >= h ? k - h : 0;
  first = std::min(centred, n - size);
}

Derivatives local_polynomial_derivatives(const std::vector<double>& times, const Vec3* values, size_t first, size_t size, size_t k) {
  // A cubic when the window has room for it (5 frames or more): on a centred window its second
  // derivative is the quadratic's; where the window is one-sided (the clip's first and last frames) a
  // quartic, so that the estimate's bias stays of the order of the centred one's instead of growing
  // with the third derivative times the offset from the window's centre.
  const bool centred = 2 * (k - first) + 1 == size;
  const int terms = size >= 5 ? (centred ? 4 : 5) : 3;
  // Times relative to t_k, scaled by the window's span: the normal matrix stays well conditioned.
  const double span = std::max(times[first + size - 1] - times[first], 1e-300);
  using Mat5 = Eigen::Matrix<double, 5, 5>;
  Mat5 normal = Mat5::Zero();
  Eigen::Matrix<double, 5, 3> rhs = Eigen::Matrix<double, 5, 3>::Zero();  // columns: x, y, z
  for (size_t i = first; i < first + size; ++i) {
    const double d = (times[i] - times[k]) / span;
    Eigen::Matrix<double, 5, 1> basis;
    basis << 1.0, d, d * d, d * d * d, d * d * d * d;
    basis.tail(5 - terms).setZero();
    normal += basis * basis.transpose();
    rhs += basis * values[i - first].transpose();
  }
  for (int unused = terms; unused < 5; ++unused) normal(unused, unused) = 1.0;  // identity rows: coefficient 0
  const Eigen::Matrix<double, 5, 3> coeff = normal.ldlt().solve(rhs);
  Derivatives out;
  out.first = coeff.row(1).transpose() / span;
  out.second = 2.0 * coeff.row(2).transpose() / (span * span);
  return out;
}

}  // namespace tsk::dynamics
