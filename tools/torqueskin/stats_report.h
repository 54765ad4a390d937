// The paper's two-way tables (text) and their JSON form: shared by `stats` (on a CSV) and `eval`
// (on the nine (deg f_r, deg f_s) cells it measured), so both print the same analysis the same way.
#pragma once
#include <string>
#include <vector>

#include <torqueskin/stats.h>

namespace tsk::cli {

// Everything the two report formats print.
struct StatsReport {
  std::string file;
  std::string value_name;
  stats::CellGrid grid;
  std::vector<stats::Summary> marginal_a, marginal_b;
  stats::Summary total;
  stats::AnovaTable anova;
  double alpha = 0.05;
  bool tested_a = false, tested_b = false;  // main effect significant, so post hoc comparisons were run
  std::vector<stats::PairwiseComparison> posthoc_a, posthoc_b;
};

// ANOVA, marginals and (for significant main effects) Scheffé post hoc tests of `grid`.
// Throws tsk::Error as stats::two_way_anova does.
StatsReport analyse_two_way(const std::string& file, const std::string& value_name, stats::CellGrid grid, double alpha);

std::string text_report(const StatsReport& r);
std::string json_report(const StatsReport& r);  // pretty-printed, ends in a newline

// Small formatting helpers the reports use.
std::string format(const char* fmt, double x);

}  // namespace tsk::cli
