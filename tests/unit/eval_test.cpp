// eval's nine-cell study: reusing one fit per fold equals fitting every cell from scratch; the CSV
// format; the ANOVA on eval's grid equals the ANOVA of `stats` on the CSV; the recommendation rule.
#include <gtest/gtest.h>
#include <torqueskin/fit.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "eval/blend_degrees.h"
#include "eval/degree_choice.h"
#include "eval/degree_csv.h"
#include "eval/degree_study.h"
#include "eval/method_comparison.h"
#include "fit/example_set.h"
#include "stats/anova.h"
#include "stats/samples_csv.h"

namespace {

using namespace tsk;

const ExampleSet& arm() {
  static const ExampleSet set = load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/arm/manifest.json");
  return set;
}

std::vector<size_t> all_examples(const ExampleSet& s) {
  std::vector<size_t> v(s.examples.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

TEST(EvalReuse, EveryCellEqualsAFitFromScratch) {
  const ExampleSet& set = arm();
  FitOptions opt;
  FitReport report;
  const TorqueModel fitted = fit_model(set, opt, &report);
  const std::vector<size_t> all = all_examples(set);
  const std::vector<DegreeCell> cells = measure_degree_cells(fitted, report, set, set, all, 0);
  ASSERT_EQ(cells.size(), 9u);
  for (const DegreeCell& c : cells) {
    FitOptions o = opt;
    o.fr_degree = c.fr;
    o.fs_degree = c.fs;
    const TorqueModel scratch = fit_model(set, o);
    const TorqueModel reused = with_blend_degrees(fitted, report, c.fr, c.fs);
    EXPECT_EQ(scratch.rotation_blend, reused.rotation_blend) << c.fr << "," << c.fs;
    EXPECT_EQ(scratch.scale_blend, reused.scale_blend) << c.fr << "," << c.fs;
    EXPECT_EQ(scratch.predictor_min, reused.predictor_min);
    EXPECT_EQ(scratch.predictor_max, reused.predictor_max);
    const auto errors = model_squared_errors(scratch, set, set, all);
    EXPECT_EQ(errors, c.squared) << "cell f_r " << c.fr << ", f_s " << c.fs;  // bit for bit
  }
}

TEST(EvalReuse, FoldsSkipWhenAnExtremeIsHeldOut) {
  const ExampleSet& set = arm();
  // Examples are angle-major with 5 torques per angle: fold f of kfold=5 holds out torque level f,
  // so folds 0 (minimum) and 4 (maximum) cannot be fitted.
  const DegreeStudy s = run_degree_study(set, nullptr, StudyProtocol::Folds, 5, FitOptions{}, false);
  ASSERT_EQ(s.skipped.size(), 2u);
  EXPECT_EQ(s.skipped[0].fold, 0u);
  EXPECT_EQ(s.skipped[1].fold, 4u);
  EXPECT_EQ(s.example.size(), 18u);
  for (size_t i : s.example) EXPECT_TRUE(i % 5 >= 1 && i % 5 <= 3);
}

TEST(EvalCsv, ColumnsRowsAndFullPrecision) {
  DegreeStudy s;
  s.example = {7, 3};
  for (int fr = 1; fr <= 3; ++fr)
    for (int fs = 1; fs <= 3; ++fs) {
      DegreeCell c{fr, fs, {{0.1 * fr + 1.0 / 3.0, 2.0 * fs}, {1e-300, 5.0}}};
      s.cells.push_back(c);
    }
  const std::vector<uint32_t> weld{0, 1, 1, 0};  // four glTF vertices on two welded ones
  const std::string path = ::testing::TempDir() + "/eval_csv_test.csv";
  write_degree_csv(path, s, weld);
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "fr_degree,fs_degree,example,vertex,sq_error");
  std::vector<std::string> rows;
  while (std::getline(f, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 9u * 2u * 4u);
  EXPECT_EQ(rows[0], "1,1,7,0,0.43333333333333335");
  EXPECT_EQ(rows[1], "1,1,7,1,2");
  EXPECT_EQ(rows[3], "1,1,7,3,0.43333333333333335");
  EXPECT_EQ(rows[4], "1,1,3,0,1e-300");
  EXPECT_EQ(rows[6], "1,1,3,2,5");
  EXPECT_EQ(rows[8], "1,2,7,0,0.43333333333333335");
  // Every value reads back exactly.
  double v = 0.0;
  ASSERT_TRUE(stats::parse_number("0.43333333333333335", v));
  EXPECT_EQ(v, 0.1 + 1.0 / 3.0);
}

TEST(EvalAnova, EqualsStatsOnTheCsv) {
  const ExampleSet& set = arm();
  const DegreeStudy s = run_degree_study(set, nullptr, StudyProtocol::InSample, 0, FitOptions{}, false);
  const std::string path = ::testing::TempDir() + "/eval_anova_test.csv";
  write_degree_csv(path, s, set.weld.weld_map);
  const stats::TwoWaySamples samples = stats::read_two_way_csv(path, {});
  EXPECT_EQ(samples.a.name, "fr_degree");
  EXPECT_EQ(samples.b.name, "fs_degree");
  EXPECT_EQ(samples.value_name, "sq_error");
  const stats::CellGrid from_csv = stats::cell_statistics({samples.a.name, samples.a.levels}, {samples.b.name, samples.b.levels},
                                                          samples.a.index, samples.b.index, samples.value);
  const stats::CellGrid from_eval = degree_grid(s, set.weld.weld_map, false);
  ASSERT_EQ(from_csv.cells.size(), 9u);
  for (size_t c = 0; c < 9; ++c) {
    EXPECT_EQ(from_csv.cells[c].n, from_eval.cells[c].n);
    EXPECT_EQ(from_csv.cells[c].mean, from_eval.cells[c].mean);
    EXPECT_EQ(from_csv.cells[c].sd, from_eval.cells[c].sd);
  }
  const stats::AnovaTable a = stats::two_way_anova(from_csv), b = stats::two_way_anova(from_eval);
  EXPECT_EQ(a.a.F, b.a.F);
  EXPECT_EQ(a.b.F, b.b.F);
  EXPECT_EQ(a.ab.F, b.ab.F);
  EXPECT_EQ(a.a.p, b.a.p);
  EXPECT_EQ(a.residual.df, b.residual.df);
  EXPECT_EQ(a.n, 9u * set.examples.size() * set.rig.vertex_count());
  // The vertex unit: one value per glTF vertex and cell, the mean of its rows.
  const stats::CellGrid per_vertex = degree_grid(s, set.weld.weld_map, true);
  EXPECT_EQ(per_vertex.cells[0].n, set.rig.vertex_count());
  EXPECT_NEAR(per_vertex.cells[4].mean, from_eval.cells[4].mean, 1e-12 * from_eval.cells[4].mean);
}

stats::CellGrid grid_of(const std::vector<double>& means, double sd, size_t n) {
  stats::CellGrid g{{"fr_degree", {"1", "2", "3"}}, {"fs_degree", {"1", "2", "3"}}, {}};
  for (double m : means) g.cells.push_back({n, m, sd});
  return g;
}

TEST(EvalRecommendation, LowestTotalDegreeNotWorseThanBestTiesToLowerFs) {
  // f_r-major: (1,1) (1,2) (1,3) (2,1) (2,2) (2,3) (3,1) (3,2) (3,3).
  const stats::CellGrid g = grid_of({10.0, 5.02, 5.0, 5.03, 5.0, 5.0, 5.0, 5.0, 4.99}, 1.0, 1000);
  const stats::AnovaTable a = stats::two_way_anova(g);
  const DegreeRecommendation r = recommend_degrees(g, a, 0.05);
  EXPECT_EQ(r.best_fr, 3);
  EXPECT_EQ(r.best_fs, 3);
  EXPECT_LT(r.p_vs_best[0], 0.05);  // (1,1) is significantly worse
  EXPECT_GE(r.p_vs_best[1], 0.05);  // (1,2) and (2,1) are not; total degree 3 each
  EXPECT_GE(r.p_vs_best[3], 0.05);
  EXPECT_EQ(r.fr, 2);  // the tie goes to the lower f_s: (2,1)
  EXPECT_EQ(r.fs, 1);
  // With f_s fixed at 2 the candidates are (1,2), (2,2), (3,2): (1,2) is acceptable.
  const DegreeRecommendation fixed = recommend_degrees(g, a, 0.05, 0, 2);
  EXPECT_EQ(fixed.fr, 1);
  EXPECT_EQ(fixed.fs, 2);
  EXPECT_TRUE(std::isnan(fixed.p_vs_best[0]));
}

TEST(EvalRecommendation, SignificantDifferencesForceHigherDegrees) {
  // Only (3,3) and (2,3) are near the best; everything else is far worse with tiny noise.
  const stats::CellGrid g = grid_of({9, 9, 9, 9, 9, 2.001, 9, 9, 2.0}, 0.01, 500);
  const DegreeRecommendation r = recommend_degrees(g, stats::two_way_anova(g), 0.05);
  EXPECT_EQ(r.fr, 2);
  EXPECT_EQ(r.fs, 3);
  // Equal means: the lowest degrees.
  const stats::CellGrid flat = grid_of({1, 1, 1, 1, 1, 1, 1, 1, 1}, 0.5, 100);
  const DegreeRecommendation f = recommend_degrees(flat, stats::two_way_anova(flat), 0.05);
  EXPECT_EQ(f.fr, 1);
  EXPECT_EQ(f.fs, 1);
}

}  // namespace
