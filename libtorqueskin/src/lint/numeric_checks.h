// The factor against the Laplacian it claims to factor (the areas and rest frames against
// restPositions are the reader's, extension/extension_reader.h), L_ff rebuilt from the areas,
// triangles and free set (fit/poisson.h):
//   L_ff[f][f] = Σ_{k ∋ f} 2 a_k,   L_ff[f][g] = −Σ_{k ∋ f,g} a_k,   P L_ff Pᵀ = L Lᵀ.
// The factor test multiplies instead of solving, so its error bound does not grow with the
// condition number: for probe vectors z, |L(Lᵀz) − P L_ff Pᵀ z| ≤ tol · (|L|(|Lᵀ||z|) + |P L_ff Pᵀ||z|)
// row by row, where float32 rounding of L and of the areas gives about 2⁻²³ and tol = kFactorTolerance
// (extension/extension_reader.h, with the extension's other tolerances).
#pragma once
#include "lint/extension_checks.h"

namespace tsk::lint {

struct NumericFindings {
  double factor_residual = 0.0;  // the largest row ratio of the factor test (0 when not run)
  bool factor_checked = false;
};

// Needs the parts of `f` the check reads to be valid (f.surface_ok, f.poisson_ok, f.factor_ok);
// skips what it cannot rely on.
NumericFindings check_model_numbers(const ExtensionFinding& f, Collector& report);

}  // namespace tsk::lint
