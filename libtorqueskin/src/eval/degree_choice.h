// From the nine cells' errors to the paper's analysis and a choice of degrees: the two-way ANOVA
// (factors fr_degree, fs_degree; tsk::stats) and the recommendation rule shared by
// `eval` and `fit --fr-degree auto --fs-degree auto`.
#pragma once
#include <string>
#include <vector>

#include "eval/degree_study.h"
#include "stats/anova.h"

namespace tsk {

// The 3×3 grid of cell statistics (A = fr_degree, B = fs_degree, levels "1".."3") over glTF
// vertices: one value per (row, glTF vertex), or with per_vertex one per glTF vertex averaged over
// the rows. Values enter in the CSV's order, so `torqueskin stats` on the CSV sees the same sums.
stats::CellGrid degree_grid(const DegreeStudy& study, const std::vector<uint32_t>& weld_map, bool per_vertex);

// The rule (docs/eval.md "Recommendation"): among the candidate cells (all nine, or the row/column
// of a fixed degree), b is the cell with the lowest mean. Cell c is "not significantly worse" than b
// when the Scheffé test of m_c − m_b over the family of the k candidate cells,
//   F = (m_c − m_b)² / ((k − 1) · MS_res · (1/n_c + 1/n_b)),  p = P(F(k − 1, df_res) > F),
// with MS_res and df_res of the two-way ANOVA, gives p ≥ alpha. The recommendation is the
// acceptable cell of lowest deg f_r + deg f_s; ties go to the lower f_s, then the lower f_r.
struct DegreeRecommendation {
  int fr = 0, fs = 0;            // recommended
  int best_fr = 0, best_fs = 0;  // lowest mean
  double alpha = 0.05;
  std::vector<int> candidate;    // cell indices (f_r-major) considered
  std::vector<double> p_vs_best; // per cell (9): Scheffé p of the difference to the best; NaN if not a candidate
};

// fixed_fr / fixed_fs: 0 = free, 1..3 = that degree is given. Throws tsk::Error when the ANOVA's
// residual is degenerate.
DegreeRecommendation recommend_degrees(const stats::CellGrid& grid, const stats::AnovaTable& anova, double alpha, int fixed_fr = 0,
                                       int fixed_fs = 0);

// `fit --fr-degree auto`: the rule (unit vertex) on the in-sample errors of a fit on every example
// of `set`, reusing its predictors, exactly as `eval --protocol in-sample` decides.
DegreeRecommendation choose_degrees_in_sample(const ExampleSet& set, const TorqueModel& fitted, const FitReport& report, double alpha,
                                              int fixed_fr, int fixed_fs, int threads);

// One sentence stating the rule with its alpha, for reports.
std::string recommendation_rule(double alpha);

}  // namespace tsk
