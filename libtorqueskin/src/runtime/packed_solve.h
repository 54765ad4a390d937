// The run-time Poisson solve (poisson.h: x = Pᵀ L⁻ᵀ L⁻¹ P b) on the stored float32 factor with the
// three right-hand-side columns packed as one 4-float row per unknown, in factor order: each factor
// entry is one 4-wide multiply-subtract, which the compiler vectorises (the GPU runtime solves in
// float32 the same way). The caller writes b already permuted (row i = b[perm[i]]) and reads the
// solution back through the same permutation, so no separate permutation passes are needed.
#pragma once
#include <cstdint>
#include <vector>

#include "model/cholesky_factor.h"

namespace tsk {

class PackedSolver {
 public:
  explicit PackedSolver(const CholeskyFactor<float>& factor);
  uint32_t size() const { return n_; }
  // x: 4·size() floats, row i = (b_x, b_y, b_z, ·) of unknown perm[i]; overwritten by the solution.
  void solve(float* x) const;

 private:
  uint32_t n_ = 0;
  struct Entry {
    uint32_t index;  // the other row / column of a strictly-lower entry
    float value;
  };
  // Per pass, the entries of each row in the order visited: forward the strictly-lower entries of
  // row i of L (rows ascending), backward those of column j (columns descending, as Lᵀ's rows).
  std::vector<uint32_t> forward_ptr_, backward_ptr_;
  std::vector<Entry> forward_, backward_;
  std::vector<float> inv_diagonal_;
};

}  // namespace tsk
