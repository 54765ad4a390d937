#include "eval/degree_choice.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "fit/example_set.h"
#include "stats/scheffe.h"
#include "util/parallel.h"

namespace tsk {

stats::CellGrid degree_grid(const DegreeStudy& study, const std::vector<uint32_t>& weld_map, bool per_vertex) {
  return degree_grid(study.cells, weld_map, per_vertex);
}

stats::CellGrid degree_grid(const std::vector<DegreeCell>& cells, const std::vector<uint32_t>& weld_map, bool per_vertex) {
  std::vector<uint32_t> la, lb;
  std::vector<double> values;
  for (const DegreeCell& c : cells) {
    const std::vector<double> v = gltf_vertex_errors(c.squared, weld_map, per_vertex);
    la.insert(la.end(), v.size(), static_cast<uint32_t>(c.fr - 1));
    lb.insert(lb.end(), v.size(), static_cast<uint32_t>(c.fs - 1));
    values.insert(values.end(), v.begin(), v.end());
  }
  return stats::cell_statistics({"fr_degree", {"1", "2", "3"}}, {"fs_degree", {"1", "2", "3"}}, la, lb, values);
}

DegreeRecommendation recommend_degrees(const stats::CellGrid& grid, const stats::AnovaTable& anova, double alpha, int fixed_fr,
                                       int fixed_fs) {
  if (grid.cells.size() != 9) throw Error("recommend_degrees: expected the 3x3 grid of (deg f_r, deg f_s) cells");
  if (!(anova.residual.ms > 0.0) || !(anova.residual.df > 0.0))
    throw Error("recommend_degrees: the residual variance is zero, so no cell can be tested against another");
  DegreeRecommendation r;
  r.alpha = alpha;
  r.p_vs_best.assign(9, std::numeric_limits<double>::quiet_NaN());
  std::vector<stats::Summary> groups;
  for (int c = 0; c < 9; ++c) {
    const int fr = c / 3 + 1, fs = c % 3 + 1;
    if ((fixed_fr && fr != fixed_fr) || (fixed_fs && fs != fixed_fs)) continue;
    r.candidate.push_back(c);
    groups.push_back(grid.cells[c]);
  }
  if (r.candidate.empty()) throw Error("recommend_degrees: the fixed degrees leave no candidate cell (degrees are 1..3)");
  size_t best = 0;
  for (size_t g = 1; g < groups.size(); ++g)
    if (groups[g].mean < groups[best].mean) best = g;
  r.best_fr = r.candidate[best] / 3 + 1;
  r.best_fs = r.candidate[best] % 3 + 1;
  r.p_vs_best[r.candidate[best]] = 1.0;
  if (groups.size() > 1) {
    for (const stats::PairwiseComparison& pc : stats::scheffe_pairwise(groups, anova.residual.ms, anova.residual.df, alpha)) {
      if (pc.i == best) r.p_vs_best[r.candidate[pc.j]] = pc.p;
      if (pc.j == best) r.p_vs_best[r.candidate[pc.i]] = pc.p;
    }
  }
  // Candidates are visited in the tie-break order: total degree, then f_s, then f_r.
  int chosen = -1;
  for (int total = 2; total <= 6 && chosen < 0; ++total)
    for (int fs = 1; fs <= 3 && chosen < 0; ++fs) {
      const int fr = total - fs;
      if (fr < 1 || fr > 3) continue;
      const int c = 3 * (fr - 1) + (fs - 1);
      const double p = r.p_vs_best[c];
      if (!std::isnan(p) && (p >= alpha || grid.cells[c].mean <= groups[best].mean)) chosen = c;
    }
  r.fr = chosen / 3 + 1;
  r.fs = chosen % 3 + 1;
  return r;
}

DegreeRecommendation choose_degrees_in_sample(const ExampleSet& set, const TorqueModel& fitted, const FitReport& report, double alpha,
                                              int fixed_fr, int fixed_fs, int threads) {
  DegreeStudy study;
  for (size_t i = 0; i < set.examples.size(); ++i) study.example.push_back(i);
  study.cells = measure_degree_cells(fitted, report, set, set, study.example, threads);
  const stats::CellGrid grid = degree_grid(study, set.weld.weld_map, true);
  return recommend_degrees(grid, stats::two_way_anova(grid), alpha, fixed_fr, fixed_fs);
}

std::vector<DegreeRecommendation> choose_channel_degrees_in_sample(const ExampleSet& set, const TorqueModel& fitted,
                                                                   const FitReport& report, double alpha, int fixed_fr, int fixed_fs,
                                                                   int threads) {
  std::vector<size_t> all(set.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<DegreeRecommendation> out;
  for (size_t k = 0; k < fitted.channels.size(); ++k) {
    std::vector<DegreeCell> cells(9);
    parallel_for(9, resolve_threads(threads), [&](size_t c) {
      cells[c].fr = static_cast<int>(c / 3 + 1);
      cells[c].fs = static_cast<int>(c % 3 + 1);
      cells[c].squared = model_squared_errors(with_channel_blend_degrees(fitted, report, {k}, cells[c].fr, cells[c].fs), set, set, all);
    });
    // Measured on the channel's region, as eval's per-channel study measures it: elsewhere its degrees
    // change nothing, and the whole mesh would drown the effect (docs/eval.md "Several torque channels").
    std::vector<uint32_t> region_map;
    for (uint32_t v : channel_region(fitted, {k})) region_map.push_back(set.weld.weld_map[v]);
    if (region_map.empty()) region_map = set.weld.weld_map;  // a channel that moves no triangle
    const stats::CellGrid grid = degree_grid(cells, region_map, true);
    out.push_back(recommend_degrees(grid, stats::two_way_anova(grid), alpha, fixed_fr, fixed_fs));
  }
  return out;
}

std::string recommendation_rule(double alpha) {
  char a[32];
  std::snprintf(a, sizeof a, "%g", alpha);
  return std::string("the lowest degrees whose cell mean is not significantly worse than the best cell's: a cell is acceptable when the ") +
         "Scheffe test of its difference to the best cell, over the family of candidate cells with the two-way ANOVA's MS_residual, gives "
         "p >= " +
         a + "; among acceptable cells the lowest deg f_r + deg f_s wins, ties to the lower f_s, then the lower f_r";
}

}  // namespace tsk
