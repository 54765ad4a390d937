// eval's nine-cell study: reusing one fit per fold equals fitting every cell from scratch; the CSV
// format; the ANOVA on eval's grid equals the ANOVA of `stats` on the CSV; the recommendation rule.
#include <gtest/gtest.h>
#include <torqueskin/fit.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "eval/blend_degrees.h"
#include "eval/degree_choice.h"
#include "eval/degree_csv.h"
#include "eval/degree_study.h"
#include "eval/heldout_rig.h"
#include "eval/method_comparison.h"
#include "eval/paired_comparison.h"
#include "eval/study_folds.h"
#include "fit/example_set.h"
#include "stats/anova.h"
#include "stats/paired_t_test.h"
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

// The message of the tsk::Error `f` throws ("" when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The arm's examples are angle-major: 6 angles (0, 24, ..., 120 deg) x 5 torques.
TEST(EvalAngleProtocols, ExtrapolateHoldsOutTheLargestAngles) {
  const ExampleSet& set = arm();
  const std::vector<StudyFold> folds = study_folds(set, StudyProtocol::ExtrapolateAngle, 2);
  ASSERT_EQ(folds.size(), 1u);
  std::vector<size_t> want_train, want_test;
  for (size_t i = 0; i < 30; ++i) (i >= 20 ? want_test : want_train).push_back(i);
  EXPECT_EQ(folds[0].train, want_train);
  EXPECT_EQ(folds[0].test, want_test);
  ASSERT_EQ(folds[0].test_angles.size(), 2u);
  EXPECT_NEAR(folds[0].test_angles[0] * 180.0 / std::acos(-1.0), 96.0, 1e-6);
  EXPECT_NEAR(folds[0].test_angles[1] * 180.0 / std::acos(-1.0), 120.0, 1e-6);
  // Every held-out angle lies above every training angle.
  for (size_t i : folds[0].train)
    for (size_t j : folds[0].test) EXPECT_LT(torque_joint_angle(set, i), torque_joint_angle(set, j));
}

TEST(EvalAngleProtocols, LeaveOneAngleOutHoldsOutEachAngleOnce) {
  const ExampleSet& set = arm();
  const std::vector<StudyFold> folds = study_folds(set, StudyProtocol::LeaveOneAngleOut, 0);
  ASSERT_EQ(folds.size(), 6u);
  std::vector<int> seen(30, 0);
  for (size_t g = 0; g < folds.size(); ++g) {
    ASSERT_EQ(folds[g].test.size(), 5u);
    ASSERT_EQ(folds[g].train.size(), 25u);
    for (size_t i : folds[g].test) {
      ++seen[i];
      EXPECT_EQ(i / 5, g);  // angle-major: fold g holds angle g
    }
  }
  for (int n : seen) EXPECT_EQ(n, 1);
  // The study measures every example once, the baselines on the same rows.
  const DegreeStudy study = run_degree_study(set, nullptr, StudyProtocol::LeaveOneAngleOut, 0, FitOptions{});
  EXPECT_EQ(study.example.size(), 30u);
  EXPECT_TRUE(study.skipped.empty());
  ASSERT_EQ(study.baselines.size(), 3u);
  for (const MethodErrors& m : study.baselines) EXPECT_EQ(m.squared.size(), 30u);
  // Measured at angles it never trained on, the torque model errs more than in-sample.
  const DegreeStudy in_sample = run_degree_study(set, nullptr, StudyProtocol::InSample, 0, FitOptions{}, false);
  EXPECT_GT(study.cell(2, 2).mean(), in_sample.cell(2, 2).mean());
}

TEST(EvalAngleProtocols, ClearErrors) {
  const ExampleSet& set = arm();
  std::string e = error_of([&] { study_folds(set, StudyProtocol::ExtrapolateAngle, 6); });
  EXPECT_NE(e.find(set.manifest.path), std::string::npos) << e;
  EXPECT_NE(e.find("1 <= K < 6"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { study_folds(set, StudyProtocol::ExtrapolateAngle, 0); }), "");
  // One angle only: the first five examples (angle 0, every torque).
  ExampleSet one_angle = set;
  one_angle.examples.resize(5);
  for (StudyProtocol p : {StudyProtocol::ExtrapolateAngle, StudyProtocol::LeaveOneAngleOut}) {
    e = error_of([&] { study_folds(one_angle, p, 1); });
    EXPECT_NE(e.find(set.manifest.path), std::string::npos) << e;
    EXPECT_NE(e.find("one angle"), std::string::npos) << e;
  }
  // The maximum torque only at the largest angle: holding that angle out leaves no training example
  // at the maximum torque (skipped under leave-one-angle-out; nothing left under extrapolate-angle=1).
  ExampleSet max_at_one_angle = set;
  for (size_t i = 0; i < 25; ++i)
    if (max_at_one_angle.examples[i].torque == set.torque_max) max_at_one_angle.examples[i].torque = 0.9 * set.torque_max;
  const DegreeStudy loao = run_degree_study(max_at_one_angle, nullptr, StudyProtocol::LeaveOneAngleOut, 0, FitOptions{}, false);
  ASSERT_EQ(loao.skipped.size(), 1u);
  EXPECT_EQ(loao.skipped[0].fold, 5u);
  EXPECT_NE(loao.skipped[0].reason.find("maximum torque"), std::string::npos);
  EXPECT_EQ(loao.example.size(), 25u);
  e = error_of([&] { run_degree_study(max_at_one_angle, nullptr, StudyProtocol::ExtrapolateAngle, 1, FitOptions{}, false); });
  EXPECT_NE(e.find("no fold of --protocol extrapolate-angle=1 could be fitted"), std::string::npos) << e;
}

TEST(EvalHeldOutRig, AnotherRigIsRefusedNamingTheManifest) {
  const ExampleSet& set = arm();
  const ExampleSet own = load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/arm/heldout.json", false);
  EXPECT_EQ(error_of([&] { check_heldout_rig(set, own); }), "");
  const ExampleSet leg = load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/leg/heldout.json", false);
  std::string e = error_of([&] { run_degree_study(set, &leg, StudyProtocol::HeldOut, 0, FitOptions{}, false); });
  EXPECT_EQ(e.rfind(leg.manifest.path, 0), 0u) << e;
  EXPECT_NE(e.find("glTF vertices"), std::string::npos) << e;
  ExampleSet renamed = own;
  renamed.skeleton.name[2] = "knee";
  e = error_of([&] { check_heldout_rig(set, renamed); });
  EXPECT_NE(e.find("named 'knee'"), std::string::npos) << e;
  ExampleSet other_joint = own;
  other_joint.torque_node = set.torque_node - 1;
  e = error_of([&] { check_heldout_rig(set, other_joint); });
  EXPECT_NE(e.find("torque joint"), std::string::npos) << e;
}

TEST(PairedTest, KnownValuesAndEdgeCases) {
  // d = (1, 2, 3, 4, 5) - 0: mean 3, sd sqrt(2.5), t = 3 / (sqrt(2.5) / sqrt(5)) = 4.2426..., df 4,
  // two-sided p = 0.0132356 (scipy.stats.ttest_rel).
  const stats::PairedComparison c = stats::paired_t_test({2, 3, 4, 5, 6}, {1, 1, 1, 1, 1});
  EXPECT_NEAR(c.mean_diff, 3.0, 1e-15);
  EXPECT_NEAR(c.t, 4.242640687119285, 1e-12);
  EXPECT_EQ(c.df, 4.0);
  EXPECT_NEAR(c.p, 0.01323559956368269, 1e-12);
  EXPECT_EQ(stats::paired_t_test({1, 2, 3}, {1, 2, 3}).p, 1.0);
  EXPECT_EQ(stats::paired_t_test({2, 3, 4}, {1, 2, 3}).p, 0.0);
  EXPECT_NE(error_of([] { stats::paired_t_test({1, 2}, {1}); }), "");
  EXPECT_NE(error_of([] { stats::paired_t_test({1}, {1}); }), "");
  // Holm: sorted 0.01, 0.02, 0.04 -> 0.03, 0.04, 0.04 (monotone), back in the given order.
  const std::vector<double> h = stats::holm_adjusted({0.04, 0.01, 0.02});
  EXPECT_NEAR(h[0], 0.04, 1e-15);
  EXPECT_NEAR(h[1], 0.03, 1e-15);
  EXPECT_NEAR(h[2], 0.04, 1e-15);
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

// A NaN or infinite error is refused before any byte is written, naming the file, the line and the
// column (as fit and pose refuse non-finite arrays); an old file stays as it was.
TEST(EvalCsv, NonFiniteValuesAreRefusedBeforeWriting) {
  for (const double bad : {std::nan(""), HUGE_VAL}) {
    DegreeStudy s;
    s.example = {4};
    for (int fr = 1; fr <= 3; ++fr)
      for (int fs = 1; fs <= 3; ++fs) s.cells.push_back(DegreeCell{fr, fs, {{0.5, fr == 2 && fs == 1 ? bad : 1.0}}});
    const std::string path = ::testing::TempDir() + "/eval_csv_nan_test.csv";
    std::ofstream(path) << "old";
    try {
      write_degree_csv(path, s, {0, 1});
      ADD_FAILURE() << "a non-finite error was written";
    } catch (const FileError& e) {
      ADD_FAILURE() << "a bad value is not a file that cannot be written: " << e.what();
    } catch (const Error& e) {
      const std::string what = e.what();
      // Line 1 is the header; cell (2, 1) is the fourth, two lines each: its vertex 1 is line 9.
      EXPECT_EQ(what.rfind(path + ": not written: line 9 (fr_degree 2, fs_degree 1, example 4, vertex 1), column sq_error is ", 0), 0u)
          << what;
      EXPECT_NE(what.find(std::isnan(bad) ? "NaN" : "infinity"), std::string::npos) << what;
      EXPECT_NE(what.find("torqueskin inspect"), std::string::npos) << what;
    }
    std::ifstream f(path);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, "old");
  }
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
