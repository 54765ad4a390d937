// A shared low-rank basis for one predictor set, found at load time: the per-frame predictor work
// shrinks from 9·F to 9·r multiply-adds per triangle, with nothing changed in the asset.
//
// Why it exists: every triangle's predictor of a set is a ridge regression on the same feature matrix
// X (E examples × F features) with the same λ, so P_k = Y_kᵀ X (XᵀX + λD)⁻¹ for its targets Y_k: all
// P_k share one row space of dimension ≤ E (6 examples per torque against F = 28 features on the
// samples). With V (F × r) an orthonormal basis of that space, P_k = C_k Vᵀ and P_k x = C_k (Vᵀ x):
// one small mat-vec per frame (z = Vᵀ x) and 9·r per triangle instead of 9·F.
//
// The basis is derived from the stored float32 matrices (the eigenvectors of Σ_k P_kᵀ P_k) and
// accepted only when it reproduces every stored entry within kTolerance of the set's largest entry;
// otherwise (the paper formulation's per-triangle rotational regression, a foreign writer) the
// identity basis is used and the evaluation is the plain P_k x.
#pragma once

#include <cstddef>
#include <vector>

namespace tsk {

struct PredictorBasis {
  // Largest |P_k C_k Vᵀ − P_k| entry allowed, relative to the set's largest |entry|: float32 storage
  // already rounds each entry by up to 6e-8 of itself.
  static constexpr double kTolerance = 1e-6;

  int features = 0;  // F
  int rank = 0;      // r <= F
  // F × r, column-major: column e is basis vector e (z_e = Σ_f basis[e·F + f] x_f).
  std::vector<double> basis;
  // Per triangle, r × 9, column-major by basis vector: coefficient[(k·r + e)·9 + row] = (P_k V)(row, e).
  std::vector<double> coefficients;
  double max_reconstruction_error = 0.0;  // measured, relative to the largest entry

  // z = Vᵀ x: the pose features x (F values) in this basis (rank values).
  void project(const double* x, double* z) const {
    for (int e = 0; e < rank; ++e) {
      z[e] = 0.0;
      for (int f = 0; f < features; ++f) z[e] += basis[static_cast<size_t>(e) * features + f] * x[f];
    }
  }
};

// P: #triangles × 9 × F floats, row-major per triangle ([(9k + row)·F + f], as the model stores them).
PredictorBasis derive_predictor_basis(const std::vector<float>& P, size_t triangles, int F);

}  // namespace tsk
