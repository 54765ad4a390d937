#include "runtime/packed_solve.h"

#include "runtime/packed_row.h"

namespace tsk {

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
  // The same entries by rows (ascending columns), for the forward pass as a gather.
  row_ptr_.assign(n_ + 1, 0);
  for (uint32_t r : row_) ++row_ptr_[r + 1];
  for (uint32_t i = 0; i < n_; ++i) row_ptr_[i + 1] += row_ptr_[i];
  column_.resize(row_.size());
  row_value_.resize(row_.size());
  std::vector<uint32_t> fill(row_ptr_.begin(), row_ptr_.end() - 1);
  for (uint32_t j = 0; j < n_; ++j)
    for (uint32_t p = col_ptr_[j]; p < col_ptr_[j + 1]; ++p) {
      column_[fill[row_[p]]] = j;
      row_value_[fill[row_[p]]++] = value_[p];
    }
}

void PackedSolver::solve(float* x) const {
  // Forward, L z = b, by rows: a gather over the solved rows to the left, accumulated in a register
  // (a scatter by columns would make every update wait on the previous store to the same row).
  for (uint32_t i = 0; i < n_; ++i) {
    PackedRow s = load_row(x + 4 * static_cast<size_t>(i));
    for (uint32_t p = row_ptr_[i]; p < row_ptr_[i + 1]; ++p) s -= row_value_[p] * load_row(x + 4 * static_cast<size_t>(column_[p]));
    store_row(x + 4 * static_cast<size_t>(i), s * inv_diagonal_[i]);
  }
  // Backward, Lᵀ w = z: row j of Lᵀ is column j of L, a gather.
  for (uint32_t j = n_; j-- > 0;) {
    PackedRow s = load_row(x + 4 * static_cast<size_t>(j));
    for (uint32_t p = col_ptr_[j]; p < col_ptr_[j + 1]; ++p) s -= value_[p] * load_row(x + 4 * static_cast<size_t>(row_[p]));
    store_row(x + 4 * static_cast<size_t>(j), s * inv_diagonal_[j]);
  }
}

}  // namespace tsk
