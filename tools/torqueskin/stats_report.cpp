// The paper's (APA-style) text tables and the JSON report of a two-way ANOVA (moved here from
// cmd_stats.cpp so `eval` prints its nine cells exactly as `stats` prints a CSV).
#include "stats_report.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace tsk::cli {

std::string format(const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

namespace {

using stats::CellGrid;
using stats::Effect;
using stats::PairwiseComparison;
using stats::Summary;

// The paper's (APA) style: three decimals, no leading zero before the point ("F=.546, p=.000").
std::string apa(double x) {
  std::string s = format("%.3f", x);
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  if (s.rfind("-0.", 0) == 0) s.erase(1, 1);
  return s;
}

std::string stars(double p) { return p < 0.001 ? "***" : p < 0.01 ? "**" : p < 0.05 ? "*" : "ns"; }

// "M (sd)", with the cell's n appended where the design is unbalanced (the labels carry it otherwise).
std::string m_sd(const Summary& s, bool with_n) {
  return format("%.6g", s.mean) + " (" + (std::isfinite(s.sd) ? format("%.6g", s.sd) : std::string("-")) + ")" +
         (with_n ? " n=" + std::to_string(s.n) : std::string());
}

std::string pad(const std::string& s, std::size_t width) { return s.size() >= width ? s : s + std::string(width - s.size(), ' '); }

std::string effect_line(const std::string& label, const Effect& e, double df_residual) {
  return label + ": F(" + std::to_string(static_cast<long long>(e.df)) + "," + std::to_string(static_cast<long long>(df_residual)) +
         ")=" + apa(e.F) + ", p=" + apa(e.p) + ", " + stars(e.p);
}

// The paper's summary of a post hoc test, "[Scheffe post hoc test: quadratic f_s < linear f_s, cubic f_s]":
// each level, taken in increasing mean, followed by the levels significantly larger than it (also in
// increasing mean).
std::string scheffe_line(const std::string& factor, const std::vector<std::string>& levels, const std::vector<Summary>& marginal,
                         const std::vector<PairwiseComparison>& comps, double alpha) {
  const std::size_t k = levels.size();
  std::vector<std::vector<bool>> larger(k, std::vector<bool>(k, false));  // larger[i][j]: j significantly above i
  for (const PairwiseComparison& c : comps) {
    if (!c.significant) continue;
    if (c.mean_i < c.mean_j) larger[c.i][c.j] = true;
    if (c.mean_j < c.mean_i) larger[c.j][c.i] = true;
  }
  std::vector<std::size_t> by_mean(k);
  for (std::size_t i = 0; i < k; ++i) by_mean[i] = i;
  std::stable_sort(by_mean.begin(), by_mean.end(), [&](std::size_t x, std::size_t y) { return marginal[x].mean < marginal[y].mean; });
  std::string out;
  for (const std::size_t i : by_mean) {
    std::string rhs;
    for (const std::size_t j : by_mean)
      if (larger[i][j]) rhs += (rhs.empty() ? "" : ", ") + levels[j] + " " + factor;
    if (!rhs.empty()) out += (out.empty() ? "" : "; ") + levels[i] + " " + factor + " < " + rhs;
  }
  if (out.empty()) out = "no two levels of " + factor + " differ at alpha=" + format("%g", alpha);
  return "[Scheffe post hoc test: " + out + "]";
}

nlohmann::ordered_json summary_json(const Summary& s) {
  return {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}};  // NaN (n < 2) is written as null
}

nlohmann::ordered_json posthoc_json(const stats::Factor& f, const Effect& e, bool tested, const std::vector<PairwiseComparison>& comps,
                                    const StatsReport& r) {
  nlohmann::ordered_json j;
  j["method"] = "scheffe";
  j["alpha"] = r.alpha;
  j["effect_significant"] = tested;
  j["note"] = tested ? "pairwise Scheffe tests of the observed marginal means, error term MS_residual with df=" +
                           std::to_string(static_cast<long long>(r.anova.residual.df))
                     : "the main effect of " + f.name + " is not significant at alpha=" + format("%g", r.alpha) +
                           " (p=" + format("%.4g", e.p) + "), so no post hoc comparisons were made";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const PairwiseComparison& c : comps) {
    list.push_back({{"a", f.levels[c.i]},
                    {"b", f.levels[c.j]},
                    {"mean_a", c.mean_i},
                    {"mean_b", c.mean_j},
                    {"mean_diff", c.mean_diff},
                    {"F", c.F},
                    {"p", c.p},
                    {"significant", c.significant}});
  }
  j["comparisons"] = list;
  return j;
}

}  // namespace

std::string text_report(const StatsReport& r) {
  const CellGrid& g = r.grid;
  const std::size_t na = g.a.levels.size(), nb = g.b.levels.size();
  // Columns are A's levels, rows B's, as in the paper's Figs. 5-6 with --factors f_r,f_s. As there, a
  // balanced table's labels give the n of each cell in that row or column ("linear (n=3369)",
  // "total (n=10107)"); an unbalanced one gives n inside every cell instead.
  const bool bal = r.anova.balanced;
  const std::size_t n_cell = g.cells.front().n;
  auto label = [&](const std::string& name, std::size_t n) { return bal ? name + " (n=" + std::to_string(n) + ")" : name; };
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> head{g.b.name};
  for (std::size_t i = 0; i < na; ++i) head.push_back(label(g.a.levels[i], n_cell));
  head.push_back(label("total", n_cell * na));
  table.push_back(head);
  for (std::size_t j = 0; j <= nb; ++j) {
    const bool total_row = j == nb;
    std::vector<std::string> row{total_row ? label("total", n_cell * nb) : label(g.b.levels[j], n_cell)};
    for (std::size_t i = 0; i < na; ++i) row.push_back(m_sd(total_row ? r.marginal_a[i] : g.cell(i, j), !bal));
    row.push_back(m_sd(total_row ? r.total : r.marginal_b[j], !bal));
    table.push_back(row);
  }
  std::vector<std::size_t> width(head.size(), 0);
  width[0] = std::string("M(sd)").size();
  for (const auto& row : table)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());

  std::string out = "Two-way ANOVA of " + r.value_name + " by " + g.a.name + " and " + g.b.name + " (" + r.file +
                    ", N=" + std::to_string(r.anova.n) + (r.anova.balanced ? ", balanced" : ", unbalanced") + ")\n\n";
  out += pad("M(sd)", width[0]) + "  " + g.a.name + "\n";
  for (const auto& row : table) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) line += (c ? "  " : "") + pad(row[c], width[c]);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  out += "\n";
  const double dfr = r.anova.residual.df;
  out += effect_line("Main effect for " + g.a.name, r.anova.a, dfr) + "\n";
  if (r.tested_a) out += scheffe_line(g.a.name, g.a.levels, r.marginal_a, r.posthoc_a, r.alpha) + "\n";
  out += effect_line("Main effect for " + g.b.name, r.anova.b, dfr) + "\n";
  if (r.tested_b) out += scheffe_line(g.b.name, g.b.levels, r.marginal_b, r.posthoc_b, r.alpha) + "\n";
  out += effect_line("Interaction(" + g.a.name + " * " + g.b.name + ") Effect", r.anova.ab, dfr) + "\n\n";

  const std::string ab = g.a.name + ":" + g.b.name;
  std::size_t w = std::max<std::size_t>({std::string("residual").size(), ab.size(), std::string("Source").size()});
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-*s  %15s  %8s  %15s  %10s  %10s\n", int(w), "Source", "SS", "df", "MS", "F", "p");
  out += buf;
  auto row = [&](const std::string& name, const Effect& e, bool test) {
    std::snprintf(buf, sizeof buf, "%-*s  %15.9g  %8lld  %15.9g  %10s  %10s\n", int(w), name.c_str(), e.ss, static_cast<long long>(e.df),
                  e.ms, test ? format("%.5g", e.F).c_str() : "", test ? format("%.4g", e.p).c_str() : "");
    out += buf;
  };
  row(g.a.name, r.anova.a, true);
  row(g.b.name, r.anova.b, true);
  row(ab, r.anova.ab, true);
  row("residual", r.anova.residual, false);
  out +=
      "(Type III sums of squares, sum-to-zero coding; Scheffe tests on the observed marginal means with "
      "MS_residual, alpha=" +
      format("%g", r.alpha) + ")\n";
  return out;
}

std::string json_report(const StatsReport& r) {
  using nlohmann::ordered_json;
  const CellGrid& g = r.grid;
  ordered_json j;
  j["input"] = {{"file", r.file}, {"factors", {g.a.name, g.b.name}}, {"value", r.value_name}, {"n", r.anova.n}};
  j["ss_type"] = "III";
  j["balanced"] = r.anova.balanced;
  j["alpha"] = r.alpha;
  j["levels"] = {{g.a.name, g.a.levels}, {g.b.name, g.b.levels}};
  ordered_json cells = ordered_json::array();
  for (std::size_t i = 0; i < g.a.levels.size(); ++i)
    for (std::size_t k = 0; k < g.b.levels.size(); ++k) {
      const Summary& c = g.cell(i, k);
      cells.push_back({{"a", g.a.levels[i]}, {"b", g.b.levels[k]}, {"n", c.n}, {"mean", c.mean}, {"sd", c.sd}});
    }
  j["cells"] = cells;
  auto marginal = [](const stats::Factor& f, const std::vector<Summary>& m) {
    ordered_json list = ordered_json::array();
    for (std::size_t i = 0; i < m.size(); ++i)
      list.push_back({{"level", f.levels[i]}, {"n", m[i].n}, {"mean", m[i].mean}, {"sd", m[i].sd}});
    return list;
  };
  j["marginal"] = {{g.a.name, marginal(g.a, r.marginal_a)}, {g.b.name, marginal(g.b, r.marginal_b)}};
  j["total"] = summary_json(r.total);
  auto effect = [](const std::string& name, const Effect& e, bool test) {
    ordered_json o{{"effect", name}, {"ss", e.ss}, {"df", static_cast<long long>(e.df)}, {"ms", e.ms}};
    o["F"] = test ? ordered_json(e.F) : ordered_json(nullptr);
    o["p"] = test ? ordered_json(e.p) : ordered_json(nullptr);
    return o;
  };
  j["anova"] = {effect(g.a.name, r.anova.a, true), effect(g.b.name, r.anova.b, true), effect(g.a.name + ":" + g.b.name, r.anova.ab, true),
                effect("residual", r.anova.residual, false)};
  j["posthoc"] = {{g.a.name, posthoc_json(g.a, r.anova.a, r.tested_a, r.posthoc_a, r)},
                  {g.b.name, posthoc_json(g.b, r.anova.b, r.tested_b, r.posthoc_b, r)}};
  return j.dump(2) + "\n";
}

StatsReport analyse_two_way(const std::string& file, const std::string& value_name, stats::CellGrid grid, double alpha) {
  StatsReport r;
  r.file = file;
  r.value_name = value_name;
  r.alpha = alpha;
  r.grid = std::move(grid);
  r.anova = stats::two_way_anova(r.grid);
  r.marginal_a = stats::marginal_a(r.grid);
  r.marginal_b = stats::marginal_b(r.grid);
  r.total = stats::grand_total(r.grid);
  const double ms = r.anova.residual.ms, df = r.anova.residual.df;
  r.tested_a = r.anova.a.p < r.alpha;
  r.tested_b = r.anova.b.p < r.alpha;
  if (r.tested_a) r.posthoc_a = stats::scheffe_pairwise(r.marginal_a, ms, df, r.alpha);
  if (r.tested_b) r.posthoc_b = stats::scheffe_pairwise(r.marginal_b, ms, df, r.alpha);
  return r;
}

}  // namespace tsk::cli
