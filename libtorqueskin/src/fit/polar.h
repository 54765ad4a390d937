// Polar decomposition D = R·S (R a rotation, S symmetric), the fit's first step on every example
// gradient. The parameterisations of R and S it is stored in are the model's: model/rotation.h.
#pragma once
#include <torqueskin/types.h>

#include "model/rotation.h"

namespace tsk {

// From the SVD D = UΣVᵀ: R = UVᵀ, S = VΣVᵀ; when det(UVᵀ) < 0 the last singular pair is negated
// (so R is a proper rotation and S may then have a negative eigenvalue, which keeps R·S == D).
void polar_decompose(const Mat3& D, Mat3& R, Mat3& S);

}  // namespace tsk
