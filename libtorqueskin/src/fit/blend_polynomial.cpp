// Blend polynomials f_r(τ̂), f_s(τ̂) (Kim, Park & Jung, "Statistical Analysis of Parameters for
// Torque-Integrated Skinning", §III–IV; docs/method.md §4): their least-squares fit (the
// evaluation the runtime shares is model/blend_polynomial.h).
#include "fit/blend_polynomial.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

namespace tsk {

namespace {

void check_blend_inputs(const std::vector<double>& t, const std::vector<double>& w, int degree) {
  if (degree < 0) {
    throw Error("fit_blend_polynomial: the degree must be >= 0 (got " + std::to_string(degree) + "); the paper uses 1, 2 or 3.");
  }
  if (t.size() != w.size()) {
    throw Error("fit_blend_polynomial: got " + std::to_string(t.size()) + " torques but " + std::to_string(w.size()) +
                " weights; pass one weight per example.");
  }
  for (size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(w[i])) {
      throw Error("fit_blend_polynomial: example " + std::to_string(i) +
                  " has a non-finite torque or weight; check its torque and the fitted blend weights.");
    }
  }
  std::vector<double> sorted = t;
  std::sort(sorted.begin(), sorted.end());
  const size_t distinct = static_cast<size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  const size_t needed = static_cast<size_t>(degree) + 1;
  if (distinct < needed) {
    throw Error("fit_blend_polynomial: a degree-" + std::to_string(degree) + " blend polynomial needs at least " + std::to_string(needed) +
                " distinct torques, but the examples have " + std::to_string(distinct) +
                "; add examples at more torque levels or lower the degree.");
  }
}

}  // namespace

std::vector<double> fit_blend_polynomial(const std::vector<double>& t, const std::vector<double>& w, int degree) {
  check_blend_inputs(t, w, degree);
  const size_t needed = static_cast<size_t>(degree) + 1;
  // Vandermonde least squares, solved by QR (τ̂ lies in about [0, 1], so the system is well scaled).
  MatX A(t.size(), needed);
  VecX b(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    double power = 1.0;
    for (size_t d = 0; d < needed; ++d) {
      A(i, d) = power;
      power *= t[i];
    }
    b(i) = w[i];
  }
  const VecX c = A.colPivHouseholderQr().solve(b);
  return std::vector<double>(c.data(), c.data() + c.size());
}

std::vector<double> fit_pinned_blend_polynomial(const std::vector<double>& t, const std::vector<double>& w, int degree) {
  check_blend_inputs(t, w, degree);
  std::vector<double> f(static_cast<size_t>(degree) + 1, 0.0);
  if (degree == 0) return f;  // f(1) = 1 cannot hold: the constant 0 (no torque effect)
  f[1] = 1.0;
  if (degree == 1) return f;
  // g(t) = Σ_j g_j t^j (j < degree − 1): basis t^(j+1)(1 − t), fitted to w − t.
  const int free = degree - 1;
  MatX A(t.size(), free);
  VecX b(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    double power = t[i];
    for (int j = 0; j < free; ++j) {
      A(i, j) = power * (1.0 - t[i]);
      power *= t[i];
    }
    b(i) = w[i] - t[i];
  }
  const VecX g = A.colPivHouseholderQr().solve(b);
  for (int j = 0; j < free; ++j) {  // t^(j+1) − t^(j+2)
    f[j + 1] += g(j);
    f[j + 2] -= g(j);
  }
  return f;
}

}  // namespace tsk
