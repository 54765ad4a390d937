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
  // Rows visited level by level (fit/poisson.h solve_levels): rows of one level do not depend on
  // each other, so the processor overlaps consecutive rows instead of waiting on each one's result;
  // every row still computes the same sum.
  const SolveLevels levels = solve_levels(n_, f.col_ptr, f.row_index);
  auto schedule = [](const std::vector<std::vector<Entry>>& deps, const std::vector<uint32_t>& order, std::vector<uint32_t>& ptr,
                     std::vector<Entry>& entries) {
    ptr.assign(1, 0);
    for (uint32_t i : order) {
      entries.insert(entries.end(), deps[i].begin(), deps[i].end());
      ptr.push_back(static_cast<uint32_t>(entries.size()));
    }
  };
  forward_row_ = levels.forward_rows;
  backward_row_ = levels.backward_rows;
  schedule(rows, forward_row_, forward_ptr_, forward_);
  schedule(columns, backward_row_, backward_ptr_, backward_);
}

void PackedSolver::solve(float* x) const {
  // Forward, L z = b, by rows: a gather over solved rows, accumulated in registers (a scatter by
  // columns would make every update wait on the previous store to the same row). Backward, Lᵀ w = z:
  // row j of Lᵀ is column j of L, a gather too. Both in level order.
  auto pass = [x, this](const std::vector<uint32_t>& order, const std::vector<uint32_t>& ptr, const std::vector<Entry>& entries) {
    for (uint32_t r = 0; r < n_; ++r) {
      const size_t i = order[r];
      const PackedRow sum = gather(x, entries.data() + ptr[r], entries.data() + ptr[r + 1]);
      store_row(x + 4 * i, (load_row(x + 4 * i) - sum) * inv_diagonal_[i]);
    }
  };
  pass(forward_row_, forward_ptr_, forward_);
  pass(backward_row_, backward_ptr_, backward_);
}

}  // namespace tsk
