// The prefactored Poisson system as a model stores it and the runtime uses it (the system itself and
// its factoring are fit/poisson.h): the sparse Cholesky factor with its permutation, the reference
// solve, and the level sets of the two triangular solves.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

// A lower-triangular sparse factor in compressed-column form (row indices ascending within a column,
// the diagonal first), and the permutation of the factorisation:  P · L_ff · Pᵀ = L · Lᵀ, where
// (P v)[i] = v[perm[i]]. Templated on the value type: double at fit time, float as stored in the asset.
template <typename Real>
struct CholeskyFactor {
  uint32_t n = 0;
  std::vector<uint32_t> perm;       // n entries, a permutation of 0..n-1
  std::vector<uint32_t> col_ptr;    // n + 1 entries
  std::vector<uint32_t> row_index;  // nnz entries
  std::vector<Real> values;         // nnz entries
};

// Solves L_ff x = b in place for 3 right-hand-side columns (b row-major #free × 3), using the
// factor: x = Pᵀ L⁻ᵀ L⁻¹ P b. `scratch` must hold 3·n doubles. Allocation-free. Accumulates in double.
// Checks only the array sizes (throws tsk::Error); a factor read from an asset must be validated by the
// reader (perm a permutation, col_ptr monotone, rows in range, positive diagonal first).
template <typename Real>
void solve_with_factor(const CholeskyFactor<Real>& factor, double* b, double* scratch);

// Level sets of the two triangular solves with a factor's structure (compressed columns, diagonal
// first): forward, row i waits for every j with L_ij ≠ 0; backward, column j waits for every such i.
// Rows of one level are independent of each other. ptr has levels + 1 entries; rows lists each
// level's rows ascending. The GPU blob packer uses them (one dispatch per wide level); the CPU solve
// measured faster in the plain row order.
struct SolveLevels {
  std::vector<uint32_t> forward_ptr, forward_rows, backward_ptr, backward_rows;
  uint32_t forward_levels() const { return forward_ptr.empty() ? 0u : static_cast<uint32_t>(forward_ptr.size() - 1); }
  uint32_t backward_levels() const { return backward_ptr.empty() ? 0u : static_cast<uint32_t>(backward_ptr.size() - 1); }
};
SolveLevels solve_levels(uint32_t n, const std::vector<uint32_t>& col_ptr, const std::vector<uint32_t>& row_index);

struct TorqueModel;
// The float32 factor a fitted model stores (its factor_* arrays, copied).
CholeskyFactor<float> stored_factor(const TorqueModel& model);

}  // namespace tsk
