// One triangle's blended rotation, R = slerp(exp(a), exp(b), t) on the shorter arc: exactly what
// polar.h's quat_exp and slerp_shortest compute, without their libm calls for the small angles that
// dominate at run time (the default formulation's rotations are relative to the LBS gradient, a few
// degrees; the minimum- and maximum-torque predictions differ by less). There it uses Taylor series
// accurate to ~1e-16; larger angles take the reference functions. Header-only so the per-triangle loop
// inlines it.
#pragma once
#include <torqueskin/types.h>

#include "model/rotation.h"

namespace tsk {

namespace rotation_blend_detail {

// sin(x)/x for x² <= kSmall: the series through x¹²/13!, remainder below 3e-18.
constexpr double kSmall = 0.16;
inline double sinc_series(double x2) {
  return 1.0 +
         x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800 + x2 * (1.0 / 6227020800))))));
}
// cos(x) for x² <= 0.0625: the series through x¹²/12!, remainder below 3e-18.
inline double cos_series(double x2) {
  return 1.0 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600))))));
}
// atan(r)/r for r² <= 0.01: the series through r¹⁴/15, remainder below 6e-18.
inline double atanc_series(double r2) {
  return 1.0 + r2 * (-1.0 / 3 + r2 * (1.0 / 5 + r2 * (-1.0 / 7 + r2 * (1.0 / 9 + r2 * (-1.0 / 11 + r2 * (1.0 / 13 + r2 * (-1.0 / 15)))))));
}

}  // namespace rotation_blend_detail

inline Mat3 blend_rotation(const double* a, const double* b, double t) {
  using namespace rotation_blend_detail;
  const double a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const double b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  if (a2 <= 0.25 && b2 <= 0.25) {  // half angles <= 0.25
    // exp: (cos(θ/2), sin(θ/2)/θ · r), with sin(h)/θ = sinc(h)/2.
    const double ha2 = 0.25 * a2, hb2 = 0.25 * b2;
    const double sa = 0.5 * sinc_series(ha2), sb = 0.5 * sinc_series(hb2);
    const Vec4 qa(sa * a[0], sa * a[1], sa * a[2], cos_series(ha2));  // Eigen order x, y, z, w
    Vec4 qb(sb * b[0], sb * b[1], sb * b[2], cos_series(hb2));
    if (qa.dot(qb) < 0.0) qb = -qb;
    // φ = 2·atan(|qa − qb| / |qa + qb|), as slerp_shortest's atan2 form.
    const double r2 = (qa - qb).squaredNorm() / (qa + qb).squaredNorm();
    if (r2 <= 0.01) {
      const double phi = 2.0 * std::sqrt(r2) * atanc_series(r2);
      const double u = 1.0 - t;
      const double up2 = u * u * phi * phi, tp2 = t * t * phi * phi;
      if (up2 <= kSmall && tp2 <= kSmall) {
        // sin(uφ)/sin φ = u·sinc(uφ)/sinc(φ): no division by a vanishing sine.
        const double inv = 1.0 / sinc_series(phi * phi);
        Quat q;
        q.coeffs() = (u * sinc_series(up2) * inv) * qa + (t * sinc_series(tp2) * inv) * qb;
        q.coeffs().normalize();
        return q.toRotationMatrix();
      }
    }
  }
  return slerp_shortest(quat_exp(Vec3(a[0], a[1], a[2])), quat_exp(Vec3(b[0], b[1], b[2])), t).toRotationMatrix();
}

}  // namespace tsk
