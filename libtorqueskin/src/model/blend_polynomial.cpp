// Blend polynomials at run time (docs/method.md §4): clamped Horner evaluation.
#include "model/blend_polynomial.h"

#include <algorithm>

namespace tsk {

double evaluate_blend_polynomial(const std::vector<double>& coefficients, double t) {
  double value = 0.0;
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) value = value * t + *it;  // Horner
  return std::clamp(value, 0.0, 1.0);
}

}  // namespace tsk
