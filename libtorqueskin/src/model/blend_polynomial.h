// The blend functions f_r(τ̂), f_s(τ̂) of the paper (§III–IV) as the runtime evaluates them, and the
// one definition of the normalised torque τ̂ every part of torqueskin uses (the fit, the evaluator,
// the baselines; runtime_glsl/shaders/features.comp computes the same from the blob's header).
#pragma once
#include <vector>

namespace tsk {

// τ̂ = (τ − τ_min)/(τ_max − τ_min): 0 at the minimum torque, 1 at the maximum (not clamped: the
// polynomials clamp their value instead).
inline double normalized_torque(double torque, double torque_min, double torque_max) {
  return (torque - torque_min) / (torque_max - torque_min);
}

// f(t) = Σ c_d t^d for coefficients c_0..c_degree, clamped to [0, 1].
double evaluate_blend_polynomial(const std::vector<double>& coefficients, double t);

}  // namespace tsk
