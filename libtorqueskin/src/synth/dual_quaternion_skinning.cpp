#include "synth/dual_quaternion_skinning.h"

#include <string>

namespace tsk::synth {

DualQuat dual_quat_from_rigid(const Mat4& m) {
  DualQuat d;
  d.real = Quat(Mat3(m.block<3, 3>(0, 0)));
  d.real.normalize();
  const Vec3 t = m.block<3, 1>(0, 3);
  d.dual = Quat(0.0, t.x(), t.y(), t.z()) * d.real;
  d.dual.coeffs() *= 0.5;
  return d;
}

Vec3 dual_quat_blend_apply(const DualQuat* dq, const double* w, int n, const Vec3& p) {
  int pivot = 0;
  for (int k = 1; k < n; ++k)
    if (w[k] > w[pivot]) pivot = k;
  Eigen::Vector4d r = Eigen::Vector4d::Zero(), d = Eigen::Vector4d::Zero();
  for (int k = 0; k < n; ++k) {
    const double s = dq[k].real.coeffs().dot(dq[pivot].real.coeffs()) < 0.0 ? -w[k] : w[k];
    r += s * dq[k].real.coeffs();
    d += s * dq[k].dual.coeffs();
  }
  const double len = r.norm();
  if (!(len > 0.0)) throw Error("internal: dual quaternion blend of zero length");
  r /= len;
  d /= len;
  // Eigen's coeffs() are (x, y, z, w). Rotation p' = p + 2 v × (v × p + w p); translation
  // 2 (w_r v_d − w_d v_r + v_r × v_d) is the vector part of 2 d r*, valid for the blended (not exactly
  // unit) dual part too.
  const Vec3 rv = r.head<3>(), dv = d.head<3>();
  const double rw = r.w(), dw = d.w();
  const Vec3 rotated = p + 2.0 * rv.cross(rv.cross(p) + rw * p);
  return rotated + 2.0 * (rw * dv - dw * rv + rv.cross(dv));
}

namespace {
void check_inputs(const std::vector<Vec3>& rest, const std::vector<std::array<uint8_t, 4>>& joints,
                  const std::vector<std::array<float, 4>>& weights, const std::vector<Mat4>& skin) {
  if (joints.size() != rest.size() || weights.size() != rest.size()) throw Error("internal: skinning inputs have different vertex counts");
  for (const auto& j : joints)
    for (uint8_t k : j)
      if (k >= skin.size()) throw Error("internal: skin joint index " + std::to_string(int(k)) + " out of range");
}
}  // namespace

std::vector<Vec3> dual_quaternion_skin(const std::vector<Vec3>& rest, const std::vector<std::array<uint8_t, 4>>& joints,
                                       const std::vector<std::array<float, 4>>& weights, const std::vector<Mat4>& skin) {
  check_inputs(rest, joints, weights, skin);
  std::vector<DualQuat> dq(skin.size());
  for (size_t j = 0; j < skin.size(); ++j) dq[j] = dual_quat_from_rigid(skin[j]);
  std::vector<Vec3> out(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    DualQuat q[4];
    double w[4];
    int n = 0;
    for (int s = 0; s < 4; ++s) {
      if (weights[v][s] == 0.f) continue;
      q[n] = dq[joints[v][s]];
      w[n] = weights[v][s];
      ++n;
    }
    if (n == 0) throw Error("internal: vertex " + std::to_string(v) + " has no skin weight");
    out[v] = dual_quat_blend_apply(q, w, n, rest[v]);
  }
  return out;
}

std::vector<Vec3> linear_blend_skin(const std::vector<Vec3>& rest, const std::vector<std::array<uint8_t, 4>>& joints,
                                    const std::vector<std::array<float, 4>>& weights, const std::vector<Mat4>& skin) {
  check_inputs(rest, joints, weights, skin);
  std::vector<Vec3> out(rest.size());
  for (size_t v = 0; v < rest.size(); ++v) {
    Vec3 y = Vec3::Zero();
    for (int s = 0; s < 4; ++s) {
      if (weights[v][s] == 0.f) continue;
      const Mat4& m = skin[joints[v][s]];
      y += double(weights[v][s]) * (m.block<3, 3>(0, 0) * rest[v] + m.block<3, 1>(0, 3));
    }
    out[v] = y;
  }
  return out;
}

}  // namespace tsk::synth
