// The blend functions f_r(τ̂), f_s(τ̂) of the paper (§III–IV): polynomials of degree 1, 2 or 3 in the
// normalised torque τ̂ = (τ − τ_min)/(τ_max − τ_min), fitted by least squares to the per-example
// weights, clamped to [0, 1] at run time.
#pragma once
#include <torqueskin/types.h>

#include <vector>

#include "model/blend_polynomial.h"

namespace tsk {

// Coefficients c_0..c_degree (f(t) = Σ c_d t^d) of the least-squares fit to (t_i, w_i).
// Throws tsk::Error when there are fewer distinct t_i than degree + 1 (the fit would be singular);
// the message says how many distinct torques are needed. Also throws for degree < 0, different
// lengths, or non-finite values.
std::vector<double> fit_blend_polynomial(const std::vector<double>& t, const std::vector<double>& w, int degree);

// The same fit with the ends pinned, f(0) = 0 and f(1) = 1 (the all-examples fit's normalisation,
// fit/alternating_fit.h): f(t) = t + t(1 − t) g(t), g of degree − 2 fitted by least squares; degree 1
// is f(t) = t whatever the weights. Coefficients as fit_blend_polynomial's. Throws as it does.
std::vector<double> fit_pinned_blend_polynomial(const std::vector<double>& t, const std::vector<double>& w, int degree);

}  // namespace tsk
