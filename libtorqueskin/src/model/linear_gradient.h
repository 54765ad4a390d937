// The linear split of a deformation gradient the rest-linear formulation stores (docs/method.md §12):
// D = [r]× + S with r the axial vector of the skew part (D − Dᵀ)/2 and S = sym(D). Unlike the polar
// split (fit/polar.h) it is linear in D, so blending two predictions row by row blends their gradients,
// and composing needs no exp or slerp. A rigid rotation by θ about a splits into r = sin θ · a and
// S = I + (cos θ − 1)(I − aaᵀ), exactly; but a blend of two rotations is their matrices' blend, not a
// rotation (halfway from I to θ it shrinks vectors across a to cos(θ/2)).
#pragma once
#include <torqueskin/types.h>

namespace tsk {

// r = axial((D − Dᵀ)/2), s = the packed sym(D) (model/rotation.h pack_symmetric).
void linear_split(const Mat3& D, Vec3& r, Vec6& s);

// D = [r]× + unpack_symmetric(s): the inverse of linear_split.
Mat3 linear_compose(const Vec3& r, const Vec6& s);

}  // namespace tsk
