// The comparison table, the recommendation and the paired tests of `eval`, as text (also embedded in its
// Markdown report).
#include "eval_summary.h"

#include <cmath>
#include <cstdio>

namespace tsk::cli {

std::string method_table_text(const EvalSummary& s) {
  char buf[256];
  std::string out =
      "Against the baselines (same protocol and examples; MSE over measured examples and glTF vertices;\n"
      "length = rest bounding-box diagonal " +
      format("%.4f", s.length) + "):\n";
  std::snprintf(buf, sizeof buf, "%-24s %14s %10s %11s\n", "method", "MSE", "MSE/LBS", "RMS/length");
  out += buf;
  const DegreeRecommendation& r = s.recommendation;
  for (const MethodRow& m : s.methods) {
    std::string mark;
    if (m.fr && m.fr == r.best_fr && m.fs == r.best_fs) mark += " best";
    if (m.fr && m.fr == r.fr && m.fs == r.fs) mark += " recommended";
    std::snprintf(buf, sizeof buf, "%-24s %14.6e %10.4f %10.4f%%%s\n", m.method.c_str(), m.mse, m.mse / s.lbs_mse(),
                  100.0 * std::sqrt(m.mse) / s.length, mark.c_str());
    out += buf;
  }
  return out;
}

std::string recommendation_text(const EvalSummary& s) {
  const DegreeRecommendation& r = s.recommendation;
  std::string out = "Recommendation: --fr-degree " + std::to_string(r.fr) + " --fs-degree " + std::to_string(r.fs) + " (best cell: f_r " +
                    std::to_string(r.best_fr) + ", f_s " + std::to_string(r.best_fs) + ").\n";
  out += "Scheffe p of each cell against the best (alpha " + format("%g", r.alpha) + "):";
  for (int c = 0; c < 9; ++c)
    out += std::string(c % 3 ? "  " : "\n  ") + "f_r " + std::to_string(c / 3 + 1) + ", f_s " + std::to_string(c % 3 + 1) + ": " +
           format("%.4g", r.p_vs_best[c]);
  out += "\nRule: " + recommendation_rule(r.alpha) + ".\n";
  return out;
}

std::string paired_text(const PairedComparisons& paired, const std::string& unit) {
  std::string out = "Paired t-tests against the best cell (f_r " + std::to_string(paired.best_fr) + ", f_s " +
                    std::to_string(paired.best_fs) + "), per " + (unit == "vertex" ? "glTF vertex" : "(example, glTF vertex)") +
                    "; difference = method - best; two-sided p, Holm-adjusted over the rows:\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %14s %12s %10s %12s %12s\n", "method", "mean diff", "t", "df", "p", "p (Holm)");
  out += line;
  for (const PairedMethodTest& r : paired.rows) {
    std::snprintf(line, sizeof line, "%-24s %14.6e %12.5g %10.0f %12.4g %12.4g\n", r.method.c_str(), r.test.mean_diff, r.test.t, r.test.df,
                  r.test.p, r.p_holm);
    out += line;
  }
  return out;
}

nlohmann::ordered_json method_rows_json(const EvalSummary& s) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const MethodRow& m : s.methods) {
    nlohmann::ordered_json row{{"method", m.method}};
    if (m.fr) row["fr_degree"] = m.fr, row["fs_degree"] = m.fs;
    row["mse"] = m.mse;
    row["ratio_to_lbs"] = m.mse / s.lbs_mse();
    row["rms_over_length"] = std::sqrt(m.mse) / s.length;
    rows.push_back(row);
  }
  return rows;
}

nlohmann::ordered_json scheffe_json(const DegreeRecommendation& r) {
  nlohmann::ordered_json p = nlohmann::ordered_json::array();
  for (int c = 0; c < 9; ++c) p.push_back({{"fr_degree", c / 3 + 1}, {"fs_degree", c % 3 + 1}, {"p_vs_best", r.p_vs_best[c]}});
  return p;
}

}  // namespace tsk::cli
