// Linear predictors on pose features, fitted by ridge-regularised least squares. Used for the
// scale/shear predictors s_k(q) = H_k x(q) (Wang 2007 §4.2) and, in the LBS-relative formulation,
// for the residual rotations. docs/method.md §8: each of D_min and D_max sees few examples against 7–10
// features, so the ridge term is essential (about 1e-2 relative was best).
#pragma once
#include <torqueskin/types.h>

namespace tsk {

// Solves argmin_H Σ_i ‖H x_i − y_i‖² + λ ‖H P‖² with λ = ridge_relative · tr(XᵀX)/F, where
// X is #examples × F (row i = x_iᵀ), Y is #examples × m (row i = y_iᵀ), and P masks the columns
// that are penalised: the last column (the bias feature, constant 1) is not penalised when
// `unpenalised_bias` is true. Returns H, m × F. Works for #examples < F (the ridge makes it unique;
// with λ = 0 and a rank-deficient X the minimum-norm solution is returned). Throws tsk::Error for
// mismatched rows, no features, a negative ridge, or non-finite data.
MatX fit_ridge(const MatX& X, const MatX& Y, double ridge_relative, bool unpenalised_bias = true);

}  // namespace tsk
