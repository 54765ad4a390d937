#include "animation/keyframe_interpolation.h"

#include <algorithm>
#include <cmath>

namespace tsk {

namespace {

void normalize4(double* q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (int c = 0; c < 4; ++c) q[c] /= n;
}

// Spherical interpolation of unit quaternions a → b at s ∈ [0, 1], along the shorter arc (q and −q
// are the same rotation: the far arc would spin the joint the long way round).
void slerp(const double* a, const double* b_in, double s, double* out) {
  double b[4] = {b_in[0], b_in[1], b_in[2], b_in[3]};
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (dot < 0) {
    for (double& c : b) c = -c;
    dot = -dot;
  }
  double wa = 1.0 - s, wb = s;
  if (dot < 1.0 - 1e-9) {  // otherwise the keys are (nearly) equal: linear is exact to rounding
    const double angle = std::acos(std::min(dot, 1.0));
    const double sin_angle = std::sin(angle);
    wa = std::sin((1.0 - s) * angle) / sin_angle;
    wb = std::sin(s * angle) / sin_angle;
  }
  for (int c = 0; c < 4; ++c) out[c] = wa * a[c] + wb * b[c];
  normalize4(out);
}

}  // namespace

bool interpolation_from_name(const std::string& name, Interpolation& out) {
  if (name.empty() || name == "LINEAR")
    out = Interpolation::Linear;
  else if (name == "STEP")
    out = Interpolation::Step;
  else if (name == "CUBICSPLINE")
    out = Interpolation::CubicSpline;
  else
    return false;
  return true;
}

const char* interpolation_name(Interpolation mode) {
  switch (mode) {
    case Interpolation::Step: return "STEP";
    case Interpolation::Linear: return "LINEAR";
    case Interpolation::CubicSpline: return "CUBICSPLINE";
  }
  return "LINEAR";
}

void interpolate_keys(const std::vector<double>& times, const std::vector<double>& values, int components, Interpolation mode,
                      bool quaternion, double time, double* out) {
  const size_t n = times.size();
  const size_t nc = static_cast<size_t>(components);
  const bool cubic = mode == Interpolation::CubicSpline;
  // The value (not a tangent) of key k.
  auto key = [&](size_t k) { return values.data() + (cubic ? (3 * k + 1) * nc : k * nc); };
  auto copy = [&](const double* v) {
    std::copy(v, v + nc, out);
    if (quaternion) normalize4(out);
  };
  if (n == 1 || time <= times.front()) return copy(key(0));
  if (time >= times.back()) return copy(key(n - 1));
  // The key interval [t_k, t_k+1) holding `time`.
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), time) - times.begin()) - 1;
  const double dt = times[k + 1] - times[k];
  const double s = (time - times[k]) / dt;
  switch (mode) {
    case Interpolation::Step: return copy(key(k));
    case Interpolation::Linear:
      if (quaternion) return slerp(key(k), key(k + 1), s, out);
      for (size_t c = 0; c < nc; ++c) out[c] = (1.0 - s) * key(k)[c] + s * key(k + 1)[c];
      return;
    case Interpolation::CubicSpline: {
      const double* p0 = key(k);
      const double* b0 = values.data() + (3 * k + 2) * nc;  // key k's out-tangent
      const double* p1 = key(k + 1);
      const double* a1 = values.data() + (3 * (k + 1)) * nc;  // key k+1's in-tangent
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      for (size_t c = 0; c < nc; ++c) out[c] = h00 * p0[c] + h10 * dt * b0[c] + h01 * p1[c] + h11 * dt * a1[c];
      if (quaternion) normalize4(out);
      return;
    }
  }
}

}  // namespace tsk
