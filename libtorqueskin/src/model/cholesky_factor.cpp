// The stored factor's per-frame use: the reference triangular solves and their level sets (the GPU
// packer dispatches one level at a time). Factoring is fit-time: fit/poisson.cpp.
#include "model/cholesky_factor.h"

#include <torqueskin/model.h>

#include <algorithm>
#include <string>

#include "util/group_by_key.h"

namespace tsk {

template <typename Real>
void solve_with_factor(const CholeskyFactor<Real>& factor, double* b, double* scratch) {
  const size_t n = factor.n;
  if (factor.perm.size() != n || factor.col_ptr.size() != n + 1 || factor.row_index.size() != factor.col_ptr[n] ||
      factor.values.size() != factor.col_ptr[n]) {
    throw Error("Poisson solve: the factor's arrays are inconsistent (n = " + std::to_string(n) + ", " +
                std::to_string(factor.perm.size()) + " permutation entries, " + std::to_string(factor.col_ptr.size()) +
                " column pointers, " + std::to_string(factor.row_index.size()) + " row indices, " + std::to_string(factor.values.size()) +
                " values); the factor is corrupt, rebuild it.");
  }
  const uint32_t* cp = factor.col_ptr.data();
  const uint32_t* ri = factor.row_index.data();
  const Real* lv = factor.values.data();
  double* x = scratch;

  for (size_t i = 0; i < n; ++i) {  // x = P b
    const size_t src = 3 * static_cast<size_t>(factor.perm[i]);
    x[3 * i + 0] = b[src + 0];
    x[3 * i + 1] = b[src + 1];
    x[3 * i + 2] = b[src + 2];
  }
  // Forward, L z = x, column by column: scale by the diagonal, then scatter into the rows below.
  for (size_t j = 0; j < n; ++j) {
    const double inv_d = 1.0 / static_cast<double>(lv[cp[j]]);
    const double x0 = x[3 * j + 0] *= inv_d;
    const double x1 = x[3 * j + 1] *= inv_d;
    const double x2 = x[3 * j + 2] *= inv_d;
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) {
      const double l = static_cast<double>(lv[p]);
      double* xr = x + 3 * static_cast<size_t>(ri[p]);
      xr[0] -= l * x0;
      xr[1] -= l * x1;
      xr[2] -= l * x2;
    }
  }
  // Backward, Lᵀ w = z: row j of Lᵀ is column j of L, so each step is a gather over that column.
  for (size_t j = n; j-- > 0;) {
    double s0 = x[3 * j + 0], s1 = x[3 * j + 1], s2 = x[3 * j + 2];
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) {
      const double l = static_cast<double>(lv[p]);
      const double* xr = x + 3 * static_cast<size_t>(ri[p]);
      s0 -= l * xr[0];
      s1 -= l * xr[1];
      s2 -= l * xr[2];
    }
    const double inv_d = 1.0 / static_cast<double>(lv[cp[j]]);
    x[3 * j + 0] = s0 * inv_d;
    x[3 * j + 1] = s1 * inv_d;
    x[3 * j + 2] = s2 * inv_d;
  }
  for (size_t i = 0; i < n; ++i) {  // b = Pᵀ w
    const size_t dst = 3 * static_cast<size_t>(factor.perm[i]);
    b[dst + 0] = x[3 * i + 0];
    b[dst + 1] = x[3 * i + 1];
    b[dst + 2] = x[3 * i + 2];
  }
}

template void solve_with_factor<float>(const CholeskyFactor<float>&, double*, double*);
template void solve_with_factor<double>(const CholeskyFactor<double>&, double*, double*);

SolveLevels solve_levels(uint32_t n, const std::vector<uint32_t>& cp, const std::vector<uint32_t>& ri) {
  std::vector<uint32_t> flevel(n, 0u), blevel(n, 0u);
  uint32_t flevels = n ? 1u : 0u, blevels = n ? 1u : 0u;
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) flevel[ri[p]] = std::max(flevel[ri[p]], flevel[j] + 1);
  for (uint32_t j = n; j-- > 0;)
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) blevel[j] = std::max(blevel[j], blevel[ri[p]] + 1);
  for (uint32_t i = 0; i < n; ++i) {
    flevels = std::max(flevels, flevel[i] + 1);
    blevels = std::max(blevels, blevel[i] + 1);
  }
  SolveLevels s;
  group_by_key(flevel, flevels, s.forward_ptr, s.forward_rows);
  group_by_key(blevel, blevels, s.backward_ptr, s.backward_rows);
  return s;
}

CholeskyFactor<float> stored_factor(const TorqueModel& m) {
  CholeskyFactor<float> f;
  f.n = m.factor_n;
  f.perm = m.factor_perm;
  f.col_ptr = m.factor_col_ptr;
  f.row_index = m.factor_row_index;
  f.values = m.factor_values;
  return f;
}

}  // namespace tsk
