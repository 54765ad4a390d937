// Rotational regression (Wang, Pulli & Popović 2007, "Real-time enveloping with rotational
// regression", §4.1): a triangle's rotation, as an axis-angle vector ρ̃ in its joint frame, is
// predicted from the joint's rotation θ̃ (axis-angle, relative to rest) as ρ̃ = u · W · θ̃ with
// W ∈ SO(3) and a scalar u: 4 parameters per triangle.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

struct RotationalRegression {
  Mat3 W = Mat3::Identity();
  double u = 0.0;
  double residual = 0.0;  // Σ_i ‖u W θ̃_i − ρ̃_i‖² at the solution
};

// argmin over (W, u) of Σ_i ‖u W θ_i − ρ_i‖². Closed form (docs/method.md §8): with M = Σ ρ_i θ_iᵀ,
// W = Procrustes(sign(det M) · M) (the nearest rotation), u = tr(WᵀM) / Σ‖θ_i‖² (its sign follows
// det M). When σ3(M) <= 1e-12·σ1(M) (θ in a plane or on one axis, e.g. a hinge) both signs fit
// equally well and u >= 0 is chosen, so rounding in det M cannot flip it. When Σ‖θ_i‖² == 0 the
// joint does not move: W = I, u = 0. Throws tsk::Error when the lengths differ.
// theta, rho: #examples 3-vectors each (same length).
RotationalRegression fit_rotational_regression(const std::vector<Vec3>& theta, const std::vector<Vec3>& rho);

}  // namespace tsk
