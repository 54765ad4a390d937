// The linear split of a deformation gradient the rest-linear formulation stores (docs/method.md §12):
// D = [r]× + S with r the axial vector of the skew part (D − Dᵀ)/2 and S = sym(D). Unlike the polar
// split (fit/polar.h) it is linear in D, so blending two predictions row by row blends their gradients,
// and composing needs no exp or slerp. For a rigid rotation by θ, [r]× + S is not a rotation: |r| = sin θ
// and S = I + (cos θ − 1)(I − aaᵀ), which is exact for any D but makes the blend linear in D, not in θ.
#pragma once
#include <torqueskin/types.h>

namespace tsk {

// r = axial((D − Dᵀ)/2), s = the packed sym(D) (model/rotation.h pack_symmetric).
void linear_split(const Mat3& D, Vec3& r, Vec6& s);

// D = [r]× + unpack_symmetric(s): the inverse of linear_split.
Mat3 linear_compose(const Vec3& r, const Vec6& s);

}  // namespace tsk
