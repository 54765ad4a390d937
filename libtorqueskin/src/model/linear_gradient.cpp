#include "model/linear_gradient.h"

#include "model/rotation.h"

namespace tsk {

void linear_split(const Mat3& D, Vec3& r, Vec6& s) {
  r = Vec3(0.5 * (D(2, 1) - D(1, 2)), 0.5 * (D(0, 2) - D(2, 0)), 0.5 * (D(1, 0) - D(0, 1)));
  s = pack_symmetric(0.5 * (D + D.transpose()));
}

Mat3 linear_compose(const Vec3& r, const Vec6& s) {
  Mat3 D = unpack_symmetric(s);
  // [r]× e = r × e
  D(0, 1) -= r.z();
  D(0, 2) += r.y();
  D(1, 0) += r.z();
  D(1, 2) -= r.x();
  D(2, 0) -= r.y();
  D(2, 1) += r.x();
  return D;
}

}  // namespace tsk
