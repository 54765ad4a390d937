// Applying one triangle's predictor: y = P x, P the 9 × F block (rows: axis-angle rotation 0–2,
// scale/shear 3–8; row-major float32 as stored), x the pose features. Shared by the fit (blend
// weights are fitted against exactly what run time computes) and the evaluator.
#pragma once

namespace tsk {

inline void apply_predictor(const float* P, const double* x, int F, double* y) {
  for (int r = 0; r < 9; ++r) {
    double acc = 0.0;
    for (int f = 0; f < F; ++f) acc += static_cast<double>(P[r * F + f]) * x[f];
    y[r] = acc;
  }
}

}  // namespace tsk
