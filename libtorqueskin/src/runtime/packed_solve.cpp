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
  inv_diagonal_.resize(n_);
  std::vector<std::vector<Entry>> rows(n_), columns(n_);  // strictly-lower entries both ways
  for (uint32_t j = 0; j < n_; ++j) {
    inv_diagonal_[j] = 1.0f / f.values[f.col_ptr[j]];  // the diagonal comes first in each column
    for (uint32_t p = f.col_ptr[j] + 1; p < f.col_ptr[j + 1]; ++p) {
      columns[j].push_back({f.row_index[p], f.values[p]});
      rows[f.row_index[p]].push_back({j, f.values[p]});
    }
  }
  // Entries laid out in the order the passes visit them: the natural orders (forward ascending,
  // backward descending). Visiting the rows level by level (fit/poisson.h solve_levels, which the GPU
  // runtime needs for its parallel dispatches) measured no faster on the arm and 5% slower on the
  // 25.6k-triangle arm.
  forward_ptr_.assign(1, 0);
  for (uint32_t i = 0; i < n_; ++i) {
    forward_.insert(forward_.end(), rows[i].begin(), rows[i].end());
    forward_ptr_.push_back(static_cast<uint32_t>(forward_.size()));
  }
  backward_ptr_.assign(1, 0);
  for (uint32_t j = n_; j-- > 0;) {
    backward_.insert(backward_.end(), columns[j].begin(), columns[j].end());
    backward_ptr_.push_back(static_cast<uint32_t>(backward_.size()));
  }
}

void PackedSolver::solve(float* x) const {
  // Forward, L z = b, by rows: a gather over solved rows, accumulated in registers (a scatter by
  // columns would make every update wait on the previous store to the same row). Backward, Lᵀ w = z:
  // row j of Lᵀ is column j of L, a gather too.
  for (uint32_t i = 0; i < n_; ++i) {
    const PackedRow sum = gather(x, forward_.data() + forward_ptr_[i], forward_.data() + forward_ptr_[i + 1]);
    store_row(x + 4 * static_cast<size_t>(i), (load_row(x + 4 * static_cast<size_t>(i)) - sum) * inv_diagonal_[i]);
  }
  for (uint32_t r = 0; r < n_; ++r) {
    const uint32_t j = n_ - 1 - r;
    const PackedRow sum = gather(x, backward_.data() + backward_ptr_[r], backward_.data() + backward_ptr_[r + 1]);
    store_row(x + 4 * static_cast<size_t>(j), (load_row(x + 4 * static_cast<size_t>(j)) - sum) * inv_diagonal_[j]);
  }
}

}  // namespace tsk
