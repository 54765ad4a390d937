#include "runtime/packed_solve.h"

#include "runtime/packed_row.h"

namespace tsk {

namespace {

// Σ value · x[index] over one row's or column's entries, with four independent partial sums: one
// chain of dependent adds would wait on each one's latency (rows have ~20 entries).
template <typename Entry>
inline PackedRow gather(const float* x, const Entry* e, const Entry* end) {
  PackedRow s0 = {0.f, 0.f, 0.f, 0.f}, s1 = s0, s2 = s0, s3 = s0;
  for (; e + 4 <= end; e += 4) {
    s0 += e[0].value * load_row(x + 4 * static_cast<size_t>(e[0].index));
    s1 += e[1].value * load_row(x + 4 * static_cast<size_t>(e[1].index));
    s2 += e[2].value * load_row(x + 4 * static_cast<size_t>(e[2].index));
    s3 += e[3].value * load_row(x + 4 * static_cast<size_t>(e[3].index));
  }
  for (; e < end; ++e) s0 += e->value * load_row(x + 4 * static_cast<size_t>(e->index));
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

PackedSolver::PackedSolver(const CholeskyFactor<float>& f) : n_(f.n) {
  col_ptr_.assign(1, 0);
  inv_diagonal_.resize(n_);
  for (uint32_t j = 0; j < n_; ++j) {
    inv_diagonal_[j] = 1.0f / f.values[f.col_ptr[j]];  // the diagonal comes first in each column
    for (uint32_t p = f.col_ptr[j] + 1; p < f.col_ptr[j + 1]; ++p) by_column_.push_back({f.row_index[p], f.values[p]});
    col_ptr_.push_back(static_cast<uint32_t>(by_column_.size()));
  }
  // The same entries by rows (ascending columns), for the forward pass as a gather.
  row_ptr_.assign(n_ + 1, 0);
  for (const Entry& e : by_column_) ++row_ptr_[e.index + 1];
  for (uint32_t i = 0; i < n_; ++i) row_ptr_[i + 1] += row_ptr_[i];
  by_row_.resize(by_column_.size());
  std::vector<uint32_t> fill(row_ptr_.begin(), row_ptr_.end() - 1);
  for (uint32_t j = 0; j < n_; ++j)
    for (uint32_t p = col_ptr_[j]; p < col_ptr_[j + 1]; ++p) by_row_[fill[by_column_[p].index]++] = {j, by_column_[p].value};
}

void PackedSolver::solve(float* x) const {
  // Forward, L z = b, by rows: a gather over the solved rows to the left, accumulated in registers
  // (a scatter by columns would make every update wait on the previous store to the same row).
  for (uint32_t i = 0; i < n_; ++i) {
    const PackedRow sum = gather(x, by_row_.data() + row_ptr_[i], by_row_.data() + row_ptr_[i + 1]);
    store_row(x + 4 * static_cast<size_t>(i), (load_row(x + 4 * static_cast<size_t>(i)) - sum) * inv_diagonal_[i]);
  }
  // Backward, Lᵀ w = z: row j of Lᵀ is column j of L, a gather.
  for (uint32_t j = n_; j-- > 0;) {
    const PackedRow sum = gather(x, by_column_.data() + col_ptr_[j], by_column_.data() + col_ptr_[j + 1]);
    store_row(x + 4 * static_cast<size_t>(j), (load_row(x + 4 * static_cast<size_t>(j)) - sum) * inv_diagonal_[j]);
  }
}

}  // namespace tsk
