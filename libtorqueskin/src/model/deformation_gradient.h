// Per-triangle deformation gradients (Sumner & Popović 2004, "Deformation transfer for triangle
// meshes", §3; docs/method.md §2). The frame of a triangle (v0, v1, v2) is V = [v1−v0, v2−v0, n/√|n|] with
// n = (v1−v0)×(v2−v0): the scaled fourth vertex makes D = Ṽ V⁻¹ scale the normal direction by the
// square root of the area change. The same frame is used at fit time and at run time.
#pragma once
#include <torqueskin/types.h>

#include <cmath>

namespace tsk {

// The 3×3 frame V of a triangle (columns e1 = v1−v0, e2 = v2−v0, n/√|n|). For a degenerate triangle
// (|n| == 0) the third column is zero and the frame is singular; callers reject such triangles.
// Inline: the run-time per-triangle loop calls it every frame.
inline Mat3 triangle_frame(const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  const Vec3 e1 = v1 - v0;
  const Vec3 e2 = v2 - v0;
  const Vec3 n = e1.cross(e2);
  const double len = n.norm();
  Mat3 V;
  V.col(0) = e1;
  V.col(1) = e2;
  // n/√|n| has length √|n|: the normal column scales like an edge, so a uniform scale c of the
  // triangle gives D = c·I rather than stretching the normal by c².
  V.col(2) = len > 0.0 ? Vec3(n / std::sqrt(len)) : Vec3::Zero();
  return V;
}

// D = frame(y0, y1, y2) · rest_frame_inverse: the deformation gradient mapping the rest triangle
// (whose frame inverse is given) onto the deformed one.
inline Mat3 deformation_gradient(const Mat3& rest_frame_inverse, const Vec3& y0, const Vec3& y1, const Vec3& y2) {
  return triangle_frame(y0, y1, y2) * rest_frame_inverse;
}

}  // namespace tsk
