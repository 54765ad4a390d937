// The statistics module: incomplete beta / F tails, the two-way ANOVA (balanced and unbalanced,
// including the paper's Figs. 5-6 from their printed cell statistics), Scheffé, and the CSV reader.
#include <gtest/gtest.h>
#include <torqueskin/types.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "stats/anova.h"
#include "stats/f_distribution.h"
#include "stats/samples_csv.h"
#include "stats/scheffe.h"

namespace {

using namespace tsk::stats;

constexpr double kPi = 3.14159265358979323846;

void expect_rel(double got, double want, double tol) {
  EXPECT_NEAR(got, want, tol * std::fabs(want)) << "got " << got << ", want " << want;
}

// --- incomplete beta and the F distribution ------------------------------------------------------

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 1e-9, 0.1, 0.37, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(beta_inc(1, 1, x), x, 1e-15);
    for (double a : {0.5, 2.0, 7.5, 40.0}) {
      EXPECT_NEAR(beta_inc(a, 1, x), std::pow(x, a), 1e-14) << "a=" << a << " x=" << x;
      EXPECT_NEAR(beta_inc_complement(1, a, x), std::pow(1 - x, a), 1e-14) << "b=" << a << " x=" << x;
    }
    // I_x(2,3) = 6x^2 - 8x^3 + 3x^4.
    EXPECT_NEAR(beta_inc(2, 3, x), 6 * x * x - 8 * x * x * x + 3 * x * x * x * x, 1e-14);
  }
}

TEST(IncompleteBeta, MatchesScipy) {
  struct Case {
    double a, b, x, lower, upper;
  };
  // scipy.special.betainc / betaincc.
  const Case cases[] = {
      {0.5, 0.5, 0.3, 0.36901011956554536, 0.6309898804344546},      {10, 20, 0.3, 0.3640040810719437, 0.6359959189280557},
      {50, 0.5, 0.99, 0.3173043978741973, 0.6826956021258026},       {0.1, 10, 0.01, 0.8244896709066988, 0.17551032909330125},
      {15156, 1, 0.999, 2.5974042869406008e-07, 0.9999997402595713},  // = 0.999^15156
  };
  for (const Case& c : cases) {
    expect_rel(beta_inc(c.a, c.b, c.x), c.lower, 1e-12);
    expect_rel(beta_inc_complement(c.a, c.b, c.x), c.upper, 1e-12);
  }
}

TEST(IncompleteBeta, Symmetry) {
  for (double a : {0.3, 1.0, 2.5, 12.0, 300.0})
    for (double b : {0.7, 1.0, 4.0, 25.0, 1000.0})
      for (double x : {0.001, 0.2, 0.5, 0.8, 0.9999}) {
        const double lower = beta_inc(a, b, x);
        EXPECT_NEAR(lower, 1.0 - beta_inc(b, a, 1.0 - x), 1e-13) << a << " " << b << " " << x;
        EXPECT_NEAR(lower + beta_inc_complement(a, b, x), 1.0, 1e-14);
      }
}

TEST(IncompleteBeta, LogBeta) {
  // B(a, 1) = 1/a and B(a, 2) = 1/(a(a+1)) exactly; small arguments agree with lgamma directly.
  for (double a : {0.5, 3.0, 12.0, 15156.0, 5e5}) {
    EXPECT_NEAR(log_beta(a, 1), -std::log(a), 1e-13 * std::max(1.0, std::log(a))) << a;
    EXPECT_NEAR(log_beta(2, a), -std::log(a) - std::log1p(a), 1e-13 * std::max(1.0, std::log(a))) << a;
  }
  for (double a : {0.3, 2.0, 9.5, 11.0, 40.0})
    for (double b : {0.7, 5.0, 10.0, 33.0})
      EXPECT_NEAR(log_beta(a, b), std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b), 1e-12) << a << " " << b;
  EXPECT_NEAR(log_beta(0.5, 0.5), std::log(kPi), 1e-15);  // B(1/2, 1/2) = π
}

TEST(IncompleteBeta, RejectsBadArguments) {
  EXPECT_THROW(beta_inc(0, 1, 0.5), tsk::Error);
  EXPECT_THROW(beta_inc(1, -2, 0.5), tsk::Error);
  EXPECT_THROW(beta_inc(1, 1, 1.5), tsk::Error);
  EXPECT_THROW(f_sf(1.0, 0, 5), tsk::Error);
}

TEST(FDistribution, MatchesScipy) {
  struct Case {
    double f, d1, d2, sf;
  };
  // scipy.stats.f.sf.
  const Case cases[] = {
      {33.845, 2, 30312, 2.0782163813441456e-15}, {0.546, 2, 30312, 0.5792679282678636},    {0.001, 4, 30312, 0.9999980025332339},
      {0.342, 2, 16848, 0.7103531360486316},      {0.426, 2, 16848, 0.6531233768775545},    {3.0, 5, 10, 0.06555756209384411},
      {1e-8, 3, 7, 0.9999999999984758},           {400, 1, 1000000, 5.733087047390268e-89}, {2.5, 2, 27, 0.10089882501470847},
  };
  for (const Case& c : cases) {
    expect_rel(f_sf(c.f, c.d1, c.d2), c.sf, 1e-9);
    EXPECT_NEAR(f_sf(c.f, c.d1, c.d2) + f_cdf(c.f, c.d1, c.d2), 1.0, 1e-14);
  }
  EXPECT_EQ(f_sf(0.0, 3, 4), 1.0);
  EXPECT_EQ(f_sf(-1.0, 3, 4), 1.0);
  EXPECT_EQ(f_sf(INFINITY, 3, 4), 0.0);
}

// F(1, n) is the square of Student's t(n): P(F > t²) = P(|T| > t), with closed forms for n = 1, 2.
TEST(FDistribution, SquareOfStudentT) {
  for (double t : {0.1, 0.5, 1.0, 3.0, 20.0, 1e4}) {
    // 1 - (2/π) atan t and 1 - t/√(2+t²), written without cancellation.
    expect_rel(f_sf(t * t, 1, 1), 2.0 / kPi * std::atan(1.0 / t), 1e-11);
    const double s = std::sqrt(2.0 + t * t);
    expect_rel(f_sf(t * t, 1, 2), 2.0 / (s * (s + t)), 1e-11);
  }
  expect_rel(f_sf(2.5 * 2.5, 1, 12), 0.02791539957132524, 1e-11);  // 2 * scipy.stats.t.sf(2.5, 12)
}

// Far tail: P(F(2, n) > f) = (1 + 2f/n)^(-n/2) exactly; these are far below 1 - cdf's reach.
TEST(FDistribution, FarTailIsNotZero) {
  const double n = 30312;
  for (double f : {35.0, 70.0, 150.0, 300.0}) {
    const double exact = std::exp(-n / 2 * std::log1p(2 * f / n));
    const double p = f_sf(f, 2, n);
    EXPECT_GT(p, 0.0);
    expect_rel(p, exact, 1e-10);
  }
  expect_rel(f_sf(70, 2, n), 4.6706302058806105e-31, 1e-10);  // scipy
  expect_rel(f_sf(150, 2, n), 1.4999770348542825e-65, 1e-10);
  EXPECT_LT(f_sf(70, 2, n), 1e-30);
}

// --- the paper's tables ---------------------------------------------------------------------------

// Figs. 5-6 print rows = f_s, columns = f_r; here A = f_r, B = f_s.
CellGrid paper_grid(std::size_t n, const double mean[3][3], const double sd[3][3]) {
  CellGrid g;
  g.a = {"f_r", {"linear", "quadratic", "cubic"}};
  g.b = {"f_s", {"linear", "quadratic", "cubic"}};
  g.cells.resize(9);
  for (int fr = 0; fr < 3; ++fr)
    for (int fs = 0; fs < 3; ++fs) g.cells[fr * 3 + fs] = {n, mean[fs][fr], sd[fs][fr]};
  return g;
}

const double kLegMean[3][3] = {
    {0.00483203, 0.00478021, 0.00481102}, {0.00453176, 0.0044848, 0.00450976}, {0.00490894, 0.00485697, 0.00488836}};
const double kLegSd[3][3] = {
    {0.003402375, 0.003405308, 0.003389172}, {0.003535153, 0.00353487, 0.003524109}, {0.003367239, 0.003370255, 0.003354456}};

double round3(double x) { return std::round(x * 1000.0) / 1000.0; }

TEST(PaperTables, LegFig6) {
  const CellGrid g = paper_grid(3369, kLegMean, kLegSd);
  const AnovaTable t = two_way_anova(g);
  EXPECT_TRUE(t.balanced);
  EXPECT_EQ(t.n, 30321u);
  EXPECT_EQ(t.residual.df, 30312);
  EXPECT_EQ(t.a.df, 2);
  EXPECT_EQ(t.b.df, 2);
  EXPECT_EQ(t.ab.df, 4);
  EXPECT_DOUBLE_EQ(round3(t.b.F), 33.845);  // main effect for f_s, as printed
  EXPECT_DOUBLE_EQ(round3(t.a.F), 0.546);   // f_r
  EXPECT_DOUBLE_EQ(round3(t.ab.F), 0.001);  // interaction
  EXPECT_DOUBLE_EQ(round3(t.a.p), 0.579);
  EXPECT_LT(t.b.p, 0.001);
  EXPECT_GT(t.b.p, 0.0);
  EXPECT_DOUBLE_EQ(round3(t.ab.p), 1.000);

  // The printed totals are the pooled statistics of each row / column.
  const std::vector<Summary> fs = marginal_b(g), fr = marginal_a(g);
  EXPECT_NEAR(fs[0].mean, 0.00480775, 5e-9);
  EXPECT_NEAR(fs[1].mean, 0.00450877, 5e-9);
  EXPECT_NEAR(fs[2].mean, 0.00488476, 5e-9);
  EXPECT_NEAR(fr[1].mean, 0.00470733, 5e-9);
  EXPECT_NEAR(fs[1].sd, 0.003531084, 5e-9);
  EXPECT_NEAR(grand_total(g).sd, 0.003435639, 5e-9);
  EXPECT_EQ(fs[0].n, 10107u);

  // [Scheffe post hoc test: quadratic f_s < linear f_s, cubic f_s]
  const auto c = scheffe_pairwise(fs, t.residual.ms, t.residual.df, 0.05);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].i, 0u);  // linear vs quadratic
  EXPECT_EQ(c[0].j, 1u);
  EXPECT_TRUE(c[0].significant);
  EXPECT_GT(c[0].mean_diff, 0.0);
  EXPECT_FALSE(c[1].significant);  // linear vs cubic
  EXPECT_TRUE(c[2].significant);   // quadratic vs cubic
  EXPECT_LT(c[2].mean_diff, 0.0);
}

TEST(PaperTables, ArmFig5WithCorrectedFirstSd) {
  const double mean[3][3] = {
      {0.00291259, 0.00293518, 0.00290336}, {0.0028879, 0.00291126, 0.00287895}, {0.00292662, 0.00295322, 0.00291479}};
  double sd[3][3] = {
      {0.0022298195, 0.0022740830, 0.002221413}, {0.002259423, 0.002310925, 0.002252499}, {0.002232847, 0.002276725, 0.002226049}};
  const AnovaTable t = two_way_anova(paper_grid(1873, mean, sd));
  EXPECT_EQ(t.residual.df, 16848);
  EXPECT_DOUBLE_EQ(round3(t.b.F), 0.426);
  EXPECT_DOUBLE_EQ(round3(t.a.F), 0.342);
  EXPECT_DOUBLE_EQ(round3(t.ab.F), 0.001);
  EXPECT_DOUBLE_EQ(round3(t.b.p), 0.653);
  EXPECT_DOUBLE_EQ(round3(t.a.p), 0.711);
  EXPECT_DOUBLE_EQ(round3(t.ab.p), 1.000);
  // As printed (0.00298195) the first SD does not give the printed F values.
  sd[0][0] = 0.00298195;
  EXPECT_NE(round3(two_way_anova(paper_grid(1873, mean, sd)).b.F), 0.426);
}

// --- raw samples, balanced and unbalanced ----------------------------------------------------------

struct Design {
  Factor a, b;
  std::vector<std::uint32_t> ia, ib;
  std::vector<double> y;
};

// Random a×b design with per-cell sizes from n_of(i, j) and real effects.
template <class NOf>
Design random_design(std::size_t na, std::size_t nb, NOf n_of, unsigned seed, double offset = 0.0) {
  Design d;
  for (std::size_t i = 0; i < na; ++i) d.a.levels.push_back("a" + std::to_string(i));
  for (std::size_t j = 0; j < nb; ++j) d.b.levels.push_back("b" + std::to_string(j));
  d.a.name = "A";
  d.b.name = "B";
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      for (std::size_t k = 0; k < n_of(i, j); ++k) {
        d.ia.push_back(std::uint32_t(i));
        d.ib.push_back(std::uint32_t(j));
        d.y.push_back(offset + 0.3 * double(i) - 0.2 * double(j) + 0.15 * double(i * j % 2) + noise(rng));
      }
  return d;
}

// Independent Type III reference: least squares with sum-to-zero (effect) coding on the full design
// matrix; SS(effect) = RSS(model without the effect's columns) - RSS(full model).
struct Type3Reference {
  double ss_a, ss_b, ss_ab, rss;
};
Type3Reference type3_by_regression(const Design& d) {
  const std::size_t na = d.a.levels.size(), nb = d.b.levels.size(), n = d.y.size();
  auto code = [](std::size_t level, std::size_t k, std::size_t levels) { return level == k ? 1.0 : (level == levels - 1 ? -1.0 : 0.0); };
  const std::size_t pa = na - 1, pb = nb - 1, pab = pa * pb;
  Eigen::MatrixXd X(n, 1 + pa + pb + pab);
  Eigen::VectorXd y(n);
  for (std::size_t r = 0; r < n; ++r) {
    X(r, 0) = 1.0;
    for (std::size_t k = 0; k < pa; ++k) X(r, 1 + k) = code(d.ia[r], k, na);
    for (std::size_t k = 0; k < pb; ++k) X(r, 1 + pa + k) = code(d.ib[r], k, nb);
    for (std::size_t k = 0; k < pa; ++k)
      for (std::size_t l = 0; l < pb; ++l) X(r, 1 + pa + pb + k * pb + l) = X(r, 1 + k) * X(r, 1 + pa + l);
    y(r) = d.y[r];
  }
  auto rss_without = [&](std::size_t from, std::size_t count) {
    Eigen::MatrixXd Xr(n, X.cols() - count);
    Xr << X.leftCols(from), X.rightCols(X.cols() - from - count);
    const Eigen::VectorXd beta = Xr.colPivHouseholderQr().solve(y);
    return (y - Xr * beta).squaredNorm();
  };
  const double rss = rss_without(0, 0);
  return {rss_without(1, pa) - rss, rss_without(1 + pa, pb) - rss, rss_without(1 + pa + pb, pab) - rss, rss};
}

AnovaTable anova_of(const Design& d) { return two_way_anova(cell_statistics(d.a, d.b, d.ia, d.ib, d.y)); }

TEST(TwoWayAnova, UnbalancedMatchesRegressionTypeIII) {
  const Design d = random_design(
      3, 4, [](std::size_t i, std::size_t j) { return 2 + (i * 7 + j * 3) % 6; }, 11);
  const AnovaTable t = anova_of(d);
  const Type3Reference ref = type3_by_regression(d);
  EXPECT_FALSE(t.balanced);
  expect_rel(t.a.ss, ref.ss_a, 1e-9);
  expect_rel(t.b.ss, ref.ss_b, 1e-9);
  expect_rel(t.ab.ss, ref.ss_ab, 1e-9);
  expect_rel(t.residual.ss, ref.rss, 1e-9);
  EXPECT_EQ(t.residual.df, double(d.y.size() - 12));
  EXPECT_EQ(t.ab.df, 6);
  expect_rel(t.a.F, (ref.ss_a / 2) / (ref.rss / t.residual.df), 1e-9);
}

TEST(TwoWayAnova, UnbalancedWithSingletonCells) {
  // Cells with one sample have no SD but still count; 2 × 2 with n = 1, 3, 5, 2.
  const std::size_t sizes[2][2] = {{1, 3}, {5, 2}};
  const Design d = random_design(
      2, 2, [&](std::size_t i, std::size_t j) { return sizes[i][j]; }, 5);
  const CellGrid g = cell_statistics(d.a, d.b, d.ia, d.ib, d.y);
  EXPECT_TRUE(std::isnan(g.cell(0, 0).sd));
  const AnovaTable t = two_way_anova(g);
  const Type3Reference ref = type3_by_regression(d);
  expect_rel(t.a.ss, ref.ss_a, 1e-9);
  expect_rel(t.b.ss, ref.ss_b, 1e-9);
  expect_rel(t.ab.ss, ref.ss_ab, 1e-9);
  EXPECT_EQ(t.residual.df, 7);
}

TEST(TwoWayAnova, BalancedMatchesTextbookFormulas) {
  const std::size_t n = 6;
  const Design d = random_design(
      3, 2, [&](std::size_t, std::size_t) { return n; }, 3);
  const AnovaTable t = anova_of(d);
  EXPECT_TRUE(t.balanced);
  // SS_A = b n Σ (row mean - grand)², SS_AB = n Σ (cell - row - col + grand)², from cell means.
  double m[3][2] = {};
  for (std::size_t k = 0; k < d.y.size(); ++k) m[d.ia[k]][d.ib[k]] += d.y[k] / double(n);
  double row[3] = {}, col[2] = {}, grand = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      row[i] += m[i][j] / 2;
      col[j] += m[i][j] / 3;
      grand += m[i][j] / 6;
    }
  double ss_a = 0, ss_b = 0, ss_ab = 0;
  for (int i = 0; i < 3; ++i) ss_a += 2.0 * n * (row[i] - grand) * (row[i] - grand);
  for (int j = 0; j < 2; ++j) ss_b += 3.0 * n * (col[j] - grand) * (col[j] - grand);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) ss_ab += n * std::pow(m[i][j] - row[i] - col[j] + grand, 2);
  expect_rel(t.a.ss, ss_a, 1e-11);
  expect_rel(t.b.ss, ss_b, 1e-11);
  expect_rel(t.ab.ss, ss_ab, 1e-11);
}

TEST(TwoWayAnova, InvariantUnderShiftScaleAndOrder) {
  const Design d = random_design(
      3, 3, [](std::size_t i, std::size_t j) { return 3 + (i + 2 * j) % 4; }, 21);
  const AnovaTable t = anova_of(d);
  Design shifted = d;
  for (double& v : shifted.y) v = 1e6 + 10.0 * v;  // large offset: the two-pass cell SDs must hold up
  std::reverse(shifted.ia.begin(), shifted.ia.end());
  std::reverse(shifted.ib.begin(), shifted.ib.end());
  std::reverse(shifted.y.begin(), shifted.y.end());
  const AnovaTable s = anova_of(shifted);
  expect_rel(s.a.ss, 100.0 * t.a.ss, 1e-7);
  expect_rel(s.ab.ss, 100.0 * t.ab.ss, 1e-7);
  expect_rel(s.residual.ss, 100.0 * t.residual.ss, 1e-7);
  expect_rel(s.a.F, t.a.F, 1e-7);
  expect_rel(s.b.p, t.b.p, 1e-6);
}

TEST(TwoWayAnova, CellStatistics) {
  Factor a{"A", {"x", "y"}}, b{"B", {"u", "v"}};
  const CellGrid g = cell_statistics(a, b, {0, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 1}, {1, 2, 6, 4, 4, 9});
  EXPECT_EQ(g.cell(0, 0).n, 3u);
  EXPECT_DOUBLE_EQ(g.cell(0, 0).mean, 3.0);
  EXPECT_DOUBLE_EQ(g.cell(0, 0).sd, std::sqrt(7.0));
  EXPECT_EQ(g.cell(1, 0).n, 0u);
  EXPECT_EQ(g.cell(1, 1).sd, 0.0);
  EXPECT_EQ(g.cell(0, 1).n, 1u);
  EXPECT_TRUE(std::isnan(g.cell(0, 1).sd));
  const Summary total = grand_total(g);
  EXPECT_EQ(total.n, 6u);
  EXPECT_DOUBLE_EQ(total.mean, 26.0 / 6.0);
}

TEST(TwoWayAnova, Errors) {
  Factor a{"f_r", {"1", "2"}}, b{"f_s", {"1", "2"}};
  // Empty cell (f_r=2, f_s=1).
  try {
    two_way_anova(cell_statistics(a, b, {0, 0, 1, 0, 1}, {0, 1, 1, 0, 1}, {1, 2, 3, 4, 5}));
    FAIL();
  } catch (const tsk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("f_r=2 and f_s=1"), std::string::npos) << e.what();
  }
  // One level.
  Factor one{"f_s", {"only"}};
  EXPECT_THROW(two_way_anova(cell_statistics(a, one, {0, 1, 0, 1}, {0, 0, 0, 0}, {1, 2, 3, 4})), tsk::Error);
  // One sample per cell: no residual df.
  EXPECT_THROW(two_way_anova(cell_statistics(a, b, {0, 0, 1, 1}, {0, 1, 0, 1}, {1, 2, 3, 4})), tsk::Error);
  // Zero residual variance.
  EXPECT_THROW(two_way_anova(cell_statistics(a, b, {0, 0, 0, 1, 1}, {0, 0, 1, 0, 1}, {1, 1, 2, 3, 4})), tsk::Error);
  EXPECT_THROW(cell_statistics(a, b, {0, 2}, {0, 0}, {1, 2}), tsk::Error);
}

// --- Scheffé ----------------------------------------------------------------------------------------

TEST(Scheffe, PairwiseAgainstScipy) {
  const std::vector<Summary> groups{{10, 1.0, 0.0}, {10, 2.0, 0.0}, {10, 4.0, 0.0}};
  const auto c = scheffe_pairwise(groups, 1.0, 27.0, 0.05);
  ASSERT_EQ(c.size(), 3u);
  // F = d² / ((k-1) MS (1/n_i + 1/n_j)) = d² / 0.4; p = scipy.stats.f.sf(F, 2, 27).
  expect_rel(c[0].F, 2.5, 1e-14);
  expect_rel(c[0].p, 0.10089882501470847, 1e-10);
  EXPECT_FALSE(c[0].significant);
  expect_rel(c[1].p, 1.7759147500252333e-06, 1e-10);
  expect_rel(c[2].p, 0.0005624575282738227, 1e-10);
  EXPECT_TRUE(c[2].significant);
  EXPECT_DOUBLE_EQ(c[1].mean_diff, -3.0);
}

// --- CSV reading ------------------------------------------------------------------------------------

std::string write_temp(const std::string& name, const std::string& content) {
  std::string path = ::testing::TempDir() + "tsk_stats_" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string error_of(const std::string& path, const ColumnChoice& choice = {}) {
  try {
    read_two_way_csv(path, choice);
  } catch (const tsk::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SamplesCsv, ReadsAndSortsLevels) {
  const std::string path = write_temp("ok.csv",
                                      "\xEF\xBB\xBF"
                                      "deg_fr,deg_fs,label,err\r\n10,b,\"x, y\",1.5\r\n2,a,\"say \"\"hi\"\"\",+2\r\n\r\n"
                                      "1, b ,z, 3e-3 \r\n2,b,w,-4\r\n");
  const TwoWaySamples s = read_two_way_csv(path, {});
  EXPECT_EQ(s.a.name, "deg_fr");
  EXPECT_EQ(s.b.name, "deg_fs");
  EXPECT_EQ(s.value_name, "err");
  EXPECT_EQ(s.a.levels, (std::vector<std::string>{"1", "2", "10"}));  // numeric order
  EXPECT_EQ(s.b.levels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.a.index, (std::vector<std::uint32_t>{2, 1, 0, 1}));
  EXPECT_EQ(s.b.index, (std::vector<std::uint32_t>{1, 0, 1, 1}));
  EXPECT_EQ(s.value, (std::vector<double>{1.5, 2.0, 3e-3, -4.0}));

  const TwoWaySamples named = read_two_way_csv(path, {"label", "deg_fs", "deg_fr"});
  EXPECT_EQ(named.a.levels, (std::vector<std::string>{"say \"hi\"", "w", "x, y", "z"}));  // lexicographic
  EXPECT_EQ(named.value, (std::vector<double>{10, 2, 1, 2}));
}

TEST(SamplesCsv, NaturalOrder) {
  EXPECT_EQ(natural_order({"10", "9", "-1.5", "1e1"}), (std::vector<std::size_t>{2, 1, 0, 3}));
  EXPECT_EQ(natural_order({"linear", "quadratic", "cubic"}), (std::vector<std::size_t>{2, 0, 1}));
  EXPECT_EQ(natural_order({"2", "10", "x"}), (std::vector<std::size_t>{1, 0, 2}));
  EXPECT_EQ(natural_order({"1.0", "1", "0.5"}), (std::vector<std::size_t>{2, 1, 0}));  // ties by text
}

TEST(SamplesCsv, ErrorsNameFileLineAndColumn) {
  const std::string bad = write_temp("bad.csv", "A,B,y\n1,1,0.5\n1,2,abc\n");
  std::string e = error_of(bad);
  EXPECT_NE(e.find(bad + ": line 3, column 'y': 'abc' is not a finite number"), std::string::npos) << e;

  e = error_of(write_temp("nohead.csv", "1,2,0.5\n1,2,0.7\n"));
  EXPECT_NE(e.find("line 1 looks like data"), std::string::npos) << e;

  e = error_of(write_temp("empty.csv", ""));
  EXPECT_NE(e.find("empty"), std::string::npos) << e;

  e = error_of(bad, {"A", "C", ""});
  EXPECT_NE(e.find("no column named 'C'"), std::string::npos) << e;

  e = error_of(write_temp("short.csv", "A,B,y\n1,1,0.5\n1,2\n"));
  EXPECT_NE(e.find("line 3: 2 fields, but the header has 3"), std::string::npos) << e;

  e = error_of(write_temp("emptyval.csv", "A,B,y\n1,1,\n"));
  EXPECT_NE(e.find("line 2, column 'y': the value is empty"), std::string::npos) << e;

  e = error_of(write_temp("nan.csv", "A,B,y\n1,1,nan\n"));
  EXPECT_NE(e.find("line 2, column 'y'"), std::string::npos) << e;

  e = error_of(write_temp("quote.csv", "A,B,y\n\"1,1,2\n"));
  EXPECT_NE(e.find("line 2: a quoted field is never closed"), std::string::npos) << e;

  e = error_of(write_temp("nodata.csv", "A,B,y\n"));
  EXPECT_NE(e.find("no data rows"), std::string::npos) << e;

  e = error_of(write_temp("twocols.csv", "A,y\n1,2\n"));
  EXPECT_NE(e.find("2 column(s)"), std::string::npos) << e;

  e = error_of(::testing::TempDir() + "tsk_stats_does_not_exist.csv");
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

// Only regular files are read, through the project's regular-file reader: a folder or a device is a
// tsk::FileError (the command could not run, exit 2) naming the file, never opened or read.
TEST(SamplesCsv, OnlyRegularFilesAreRead) {
  for (const std::string& path : {::testing::TempDir(), std::string("/dev/null")}) {
    try {
      read_two_way_csv(path, {});
      ADD_FAILURE() << path << " was read";
    } catch (const tsk::FileError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": is ", 0), 0u) << what;
      EXPECT_NE(what.find("not a regular file"), std::string::npos) << what;
    } catch (const tsk::Error& e) {
      ADD_FAILURE() << path << ": not a FileError: " << e.what();
    }
  }
}

TEST(SamplesCsv, LineNumbersCountQuotedNewlines) {
  const std::string e = error_of(write_temp("multiline.csv", "A,B,y\n\"a\nb\",1,2\n1,1,x\n"));
  EXPECT_NE(e.find("line 4, column 'y'"), std::string::npos) << e;
}

}  // namespace

// eval's several-channel CSV: split by the first column "channel" in the order the file names the
// channels, each with only its own levels; the channel column is never a factor or the value.
TEST(SamplesCsv, SplitsByChannel) {
  const std::string path = write_temp("channels.csv",
                                      "channel,fr_degree,fs_degree,example,vertex,sq_error\n"
                                      "knee,1,1,0,0,0.5\nknee,2,1,0,0,0.25\n\"a,b\",1,3,0,0,1\nknee,1,1,1,0,2\n\"a,b\",1,2,0,0,4\n");
  const std::vector<ChannelSamples> c = read_channel_two_way_csv(path, {});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].channel, "knee");
  EXPECT_EQ(c[1].channel, "a,b");
  EXPECT_EQ(c[0].samples.a.name, "fr_degree");
  EXPECT_EQ(c[0].samples.b.name, "fs_degree");
  EXPECT_EQ(c[0].samples.value, (std::vector<double>{0.5, 0.25, 2}));
  EXPECT_EQ(c[0].samples.a.levels, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(c[0].samples.b.levels, (std::vector<std::string>{"1"}));
  EXPECT_EQ(c[0].samples.a.index, (std::vector<std::uint32_t>{0, 1, 0}));
  EXPECT_EQ(c[1].samples.value, (std::vector<double>{1, 4}));
  EXPECT_EQ(c[1].samples.a.levels, (std::vector<std::string>{"1"}));
  EXPECT_EQ(c[1].samples.b.levels, (std::vector<std::string>{"2", "3"}));
  EXPECT_EQ(c[1].samples.b.index, (std::vector<std::uint32_t>{1, 0}));
  // Named factors are honoured, still per channel; the channel column cannot be one of them.
  const std::vector<ChannelSamples> named = read_channel_two_way_csv(path, {"fs_degree", "example", ""});
  ASSERT_EQ(named.size(), 2u);
  EXPECT_EQ(named[0].samples.a.name, "fs_degree");
  EXPECT_EQ(named[0].samples.b.levels, (std::vector<std::string>{"0", "1"}));
  try {
    read_channel_two_way_csv(path, {"channel", "fr_degree", ""});
    ADD_FAILURE() << "the channel column was accepted as a factor";
  } catch (const tsk::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": line 1: column 'channel' names the channel"), std::string::npos) << e.what();
  }
  try {
    read_channel_two_way_csv(write_temp("nochannel.csv", "channel,a,b,y\nknee,1,1,0.5\n,1,2,0.5\n"), {});
    ADD_FAILURE() << "an empty channel name was accepted";
  } catch (const tsk::Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3, column 'channel': the channel name is empty"), std::string::npos) << e.what();
  }
  // Any other file is one unnamed layout; read_two_way_csv ignores a channel column (a factor there).
  const std::vector<ChannelSamples> plain = read_channel_two_way_csv(write_temp("plain2.csv", "A,B,y\n1,1,0.5\n1,2,1\n"), {});
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(plain[0].channel, "");
  EXPECT_EQ(read_two_way_csv(path, {}).a.name, "channel");
}
