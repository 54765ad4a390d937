// Changing a fitted model's blend-polynomial degrees without refitting its predictors: everything a
// fit computes except f_r and f_s is independent of the degrees (docs/method.md §4), and the per-example
// weights the polynomials are fitted to are in the FitReport. `eval` uses this to study the nine
// (deg f_r, deg f_s) cells from one fit per fold; `fit --fr-degree auto` to apply its choice.
#pragma once
#include <torqueskin/fit.h>

namespace tsk {

// `fitted` with f_r, f_s refitted at the given degrees to report.tau_hat / w_r / w_s, rounded to
// float32 as fit_model stores them, so the result equals fit_model(..., degrees) bit for bit.
// Throws tsk::Error when the weights cannot support a degree (too few distinct torques), or when
// the report holds no weights (a torque-blind fit).
TorqueModel with_blend_degrees(const TorqueModel& fitted, const FitReport& report, int fr_degree, int fs_degree);

}  // namespace tsk
