// Scheffé's post hoc test for all pairwise differences of a factor's level means, using the ANOVA's
// residual mean square as the error term (as statistics packages do after a factorial ANOVA).
#pragma once
#include <cstddef>
#include <vector>

#include "stats/anova.h"

namespace tsk::stats {

struct PairwiseComparison {
  std::size_t i = 0;  // level indices, i < j
  std::size_t j = 0;
  double mean_i = 0.0;
  double mean_j = 0.0;
  double mean_diff = 0.0;  // mean_i - mean_j
  double F = 0.0;          // Scheffé statistic, referred to F(k - 1, df_error)
  double p = 1.0;
  bool significant = false;  // p < alpha
};

// Every pair (i < j) of the k >= 2 groups. For the contrast ψ = m_i − m_j:
//   F = ψ² / ((k − 1) · MS_error · (1/n_i + 1/n_j)),  p = P(F(k − 1, df_error) > F).
// The groups are the factor's observed marginal means and counts (equal to the unweighted means in
// a balanced design).
std::vector<PairwiseComparison> scheffe_pairwise(const std::vector<Summary>& groups, double ms_error,
                                                 double df_error, double alpha);

}  // namespace tsk::stats
