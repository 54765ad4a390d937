// The parameterisations the model stores a gradient's polar factors in, and the runtime evaluates:
// R as an axis-angle vector (rotation_log / rotation_exp) or a quaternion, S as a 6-vector
// (xx, yy, zz, xy, xz, yz). The split itself (polar_decompose) is fit-time only: fit/polar.h.
#pragma once
#include <torqueskin/types.h>

namespace tsk {

// Symmetric 3×3 <-> 6-vector (xx, yy, zz, xy, xz, yz).
Vec6 pack_symmetric(const Mat3& S);
Mat3 unpack_symmetric(const Vec6& s);

// Axis-angle (rotation vector, |r| = angle in radians, angle in [0, π]) of a rotation matrix, and back.
// Both are robust near 0 and π (at exactly π either axis sign may come back). quat_exp returns the
// quaternion with w >= 0 for |r| <= π.
Vec3 rotation_log(const Mat3& R);
Mat3 rotation_exp(const Vec3& r);
Quat quat_exp(const Vec3& r);  // unit quaternion of the rotation vector

// Spherical interpolation on the shorter arc (q and −q are the same rotation); t outside [0, 1]
// extrapolates. Falls back to normalised lerp when the quaternions are nearly equal.
Quat slerp_shortest(const Quat& a, const Quat& b, double t);

// Angle in radians between two rotations given as unit quaternions (in [0, π]).
double quat_angle(const Quat& a, const Quat& b);

}  // namespace tsk
