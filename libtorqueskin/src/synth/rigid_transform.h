// The rigid 4×4 transforms the sample generators pose their skeletons with.
#pragma once
#include <torqueskin/types.h>

namespace tsk::synth {

// Translation t after rotation q (q taken as given: pass a unit quaternion).
inline Mat4 trs(const Vec3& t, const Quat& q) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = q.toRotationMatrix();
  m.block<3, 1>(0, 3) = t;
  return m;
}

// The inverse of a rotation-plus-translation, without a general 4×4 inverse.
inline Mat4 rigid_inverse(const Mat4& m) {
  Mat4 r = Mat4::Identity();
  r.block<3, 3>(0, 0) = m.block<3, 3>(0, 0).transpose();
  r.block<3, 1>(0, 3) = -(m.block<3, 3>(0, 0).transpose() * m.block<3, 1>(0, 3));
  return r;
}

}  // namespace tsk::synth
