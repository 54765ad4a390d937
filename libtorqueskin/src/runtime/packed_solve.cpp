#include "runtime/packed_solve.h"

#include <cstring>

namespace tsk {

namespace {

// One packed row: GCC/Clang vector extensions give one 4-wide instruction per operation on every
// target (SSE on x86-64, NEON on ARM); the compiler did not find that on its own.
typedef float Row __attribute__((vector_size(16)));

inline Row load(const float* p) {
  Row r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline void store(float* p, Row r) { std::memcpy(p, &r, sizeof r); }

}  // namespace

PackedSolver::PackedSolver(const CholeskyFactor<float>& f) : n_(f.n) {
  col_ptr_.assign(1, 0);
  inv_diagonal_.resize(n_);
  for (uint32_t j = 0; j < n_; ++j) {
    inv_diagonal_[j] = 1.0f / f.values[f.col_ptr[j]];  // the diagonal comes first in each column
    for (uint32_t p = f.col_ptr[j] + 1; p < f.col_ptr[j + 1]; ++p) {
      row_.push_back(f.row_index[p]);
      value_.push_back(f.values[p]);
    }
    col_ptr_.push_back(static_cast<uint32_t>(row_.size()));
  }
}

void PackedSolver::solve(float* x) const {
  // Forward, L z = b, by columns: scale the row by the diagonal, then scatter it into the rows below.
  for (uint32_t j = 0; j < n_; ++j) {
    const Row v = load(x + 4 * static_cast<size_t>(j)) * inv_diagonal_[j];
    store(x + 4 * static_cast<size_t>(j), v);
    for (uint32_t p = col_ptr_[j]; p < col_ptr_[j + 1]; ++p) {
      float* xr = x + 4 * static_cast<size_t>(row_[p]);
      store(xr, load(xr) - value_[p] * v);
    }
  }
  // Backward, Lᵀ w = z: row j of Lᵀ is column j of L, a gather.
  for (uint32_t j = n_; j-- > 0;) {
    Row s = load(x + 4 * static_cast<size_t>(j));
    for (uint32_t p = col_ptr_[j]; p < col_ptr_[j + 1]; ++p) s -= value_[p] * load(x + 4 * static_cast<size_t>(row_[p]));
    store(x + 4 * static_cast<size_t>(j), s * inv_diagonal_[j]);
  }
}

}  // namespace tsk
