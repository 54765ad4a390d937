// Per-triangle deformation gradients (Sumner & Popović 2004, "Deformation transfer for triangle
// meshes", §3). The frame of a triangle (v0, v1, v2) is V = [v1−v0, v2−v0, n/√|n|] with
// n = (v1−v0)×(v2−v0): the scaled fourth vertex makes D = Ṽ V⁻¹ scale the normal direction by the
// square root of the area change. The same frame is used at fit time and at run time.
#pragma once
#include <torqueskin/types.h>

namespace tsk {

// The 3×3 frame V of a triangle (columns e1 = v1−v0, e2 = v2−v0, n/√|n|). For a degenerate triangle
// (|n| == 0) the third column is zero and the frame is singular; callers reject such triangles.
Mat3 triangle_frame(const Vec3& v0, const Vec3& v1, const Vec3& v2);

// D = frame(y0, y1, y2) · rest_frame_inverse: the deformation gradient mapping the rest triangle
// (whose frame inverse is given) onto the deformed one.
Mat3 deformation_gradient(const Mat3& rest_frame_inverse, const Vec3& y0, const Vec3& y1, const Vec3& y2);

}  // namespace tsk
