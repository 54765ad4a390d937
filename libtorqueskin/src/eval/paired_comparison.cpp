// `eval --paired`: every method against the best cell, paired per vertex. The vertices' own spread
// dominates the ANOVA's MS_res (docs/eval.md "Reading"), so the Scheffé contrasts rarely separate
// cells; differences taken vertex by vertex cancel that spread.
#include "eval/paired_comparison.h"

namespace tsk {

PairedComparisons paired_against_best(const DegreeStudy& study, const std::vector<uint32_t>& weld_map, bool per_vertex) {
  // The best cell by the mean of the values the tests pair (glTF vertices): the welded mean can rank
  // near-tied cells the other way.
  size_t best = 0;
  double best_mean = 0.0;
  for (size_t c = 0; c < study.cells.size(); ++c) {
    const double m = mean_gltf_vertex_error(study.cells[c].squared, weld_map, per_vertex);
    if (c == 0 || m < best_mean) {
      best = c;
      best_mean = m;
    }
  }
  PairedComparisons out;
  out.best_fr = study.cells[best].fr;
  out.best_fs = study.cells[best].fs;
  const std::vector<double> reference = gltf_vertex_errors(study.cells[best].squared, weld_map, per_vertex);
  auto compare = [&](const std::string& method, int fr, int fs, const std::vector<std::vector<double>>& squared) {
    out.rows.push_back({method, fr, fs, stats::paired_t_test(gltf_vertex_errors(squared, weld_map, per_vertex), reference), 1.0});
  };
  for (size_t c = 0; c < study.cells.size(); ++c) {
    if (c == best) continue;
    const DegreeCell& cell = study.cells[c];
    compare("f_r deg " + std::to_string(cell.fr) + ", f_s deg " + std::to_string(cell.fs), cell.fr, cell.fs, cell.squared);
  }
  for (const MethodErrors& m : study.baselines) compare(m.method, 0, 0, m.squared);
  std::vector<double> p;
  for (const PairedMethodTest& r : out.rows) p.push_back(r.test.p);
  const std::vector<double> adjusted = stats::holm_adjusted(p);
  for (size_t r = 0; r < out.rows.size(); ++r) out.rows[r].p_holm = adjusted[r];
  return out;
}

}  // namespace tsk
