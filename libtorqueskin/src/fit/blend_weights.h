// Per-example blend weights (the paper §III, Fig. 2): the weight w_r that makes
// slerp(ρ_min, ρ_max, w_r) match the example's rotations ρ_i, and w_s that makes
// (1−w_s) S_min + w_s S_max match its scale/shear S_i, each over all triangles, area-weighted.
// Solved with Ceres (the objective for w_r is non-linear); w_s also has a closed form, used as a check.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

// w_r = argmin_w Σ_k a_k · angle(slerp(rho_min[k], rho_max[k], w), rho_i[k])², searched with Ceres
// starting from the best of w ∈ {0, 0.5, 1}; the result is not clamped (the polynomial fit and the
// run-time clamp handle the range). All vectors have #triangles entries; quaternions are unit.
// When min and max agree everywhere (no information), returns 0.
double fit_rotation_blend_weight(const std::vector<Quat>& rho_min, const std::vector<Quat>& rho_max, const std::vector<Quat>& rho_i,
                                 const std::vector<double>& area);

// w_s = argmin_w Σ_k a_k ‖(1−w) s_min[k] + w s_max[k] − s_i[k]‖² (6-vectors), solved with Ceres.
// Not clamped; returns 0 when min and max agree everywhere.
// Both fits: one parameter, single-threaded, fixed solver options (deterministic), silent; the
// shorter-arc sign of each (ρ_min, ρ_max) pair is fixed before solving and the sign of ρ_i is
// irrelevant. Zero-area triangles are ignored. Throws tsk::Error when the vectors differ in length
// or an area is negative or not finite.
double fit_scale_blend_weight(const std::vector<Vec6>& s_min, const std::vector<Vec6>& s_max, const std::vector<Vec6>& s_i,
                              const std::vector<double>& area);

// The same minimiser in closed form: Σ a (s_i − s_min)·(s_max − s_min) / Σ a ‖s_max − s_min‖²
// (0 when the denominator is 0).
double scale_blend_weight_closed_form(const std::vector<Vec6>& s_min, const std::vector<Vec6>& s_max, const std::vector<Vec6>& s_i,
                                      const std::vector<double>& area);

}  // namespace tsk
