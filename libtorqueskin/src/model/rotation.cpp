// Rotation parameterisations the model stores and the runtime evaluates (docs/method.md §2; Sumner &
// Popović 2004 and Wang et al. 2007 store R as a rotation and S as a symmetric matrix).
#include "model/rotation.h"

#include <cmath>

namespace tsk {

Vec6 pack_symmetric(const Mat3& S) {
  Vec6 s;
  s << S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2);
  return s;
}

Mat3 unpack_symmetric(const Vec6& s) {
  Mat3 S;
  S << s(0), s(3), s(4), s(3), s(1), s(5), s(4), s(5), s(2);
  return S;
}

namespace {

// Rotation vector of a unit quaternion. Choosing w >= 0 puts the angle in [0, π]; atan2 keeps full
// precision at both ends, where acos(w) or asin(|v|) would lose half the digits.
Vec3 quat_log(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  const double w = q.w();
  double factor;  // angle / s, where angle = 2·atan2(s, w)
  if (s < 1e-5) {
    // Series of 2·atan2(s, w)/s around s = 0 (w ≈ 1 there); the next term is O(s⁴) < 1e-20.
    factor = 2.0 / w * (1.0 - s * s / (3.0 * w * w));
  } else {
    factor = 2.0 * std::atan2(s, w) / s;
  }
  return factor * q.vec();
}

}  // namespace

Vec3 rotation_log(const Mat3& R) {
  // Eigen's matrix-to-quaternion conversion branches on the largest diagonal term, so it stays
  // accurate near π, where the trace-based axis formula divides by sin(angle) ≈ 0.
  return quat_log(Quat(R));
}

Quat quat_exp(const Vec3& r) {
  const double angle = r.norm();
  const double half = 0.5 * angle;
  double factor;  // sin(angle/2) / angle
  if (angle < 1e-5) {
    factor = 0.5 - angle * angle / 48.0;
  } else {
    factor = std::sin(half) / angle;
  }
  Quat q;
  q.w() = std::cos(half);
  q.vec() = factor * r;
  return q;
}

Mat3 rotation_exp(const Vec3& r) { return quat_exp(r).toRotationMatrix(); }

Quat slerp_shortest(const Quat& a, const Quat& b_in, double t) {
  const Vec4& qa = a.coeffs();
  Vec4 qb = b_in.coeffs();
  if (qa.dot(qb) < 0.0) qb = -qb;  // q and −q are the same rotation: take the shorter arc
  // Angle between the two 4-vectors, accurate for tiny angles (unlike acos of the dot product).
  const double phi = 2.0 * std::atan2((qa - qb).norm(), (qa + qb).norm());
  const double sin_phi = std::sin(phi);
  Vec4 out;
  if (sin_phi < 1e-9) {
    out = (1.0 - t) * qa + t * qb;  // nearly equal: normalised lerp has the same first-order path
  } else {
    out = (std::sin((1.0 - t) * phi) / sin_phi) * qa + (std::sin(t * phi) / sin_phi) * qb;
  }
  Quat q;
  q.coeffs() = out.normalized();
  return q;
}

double quat_angle(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace tsk
