// Statistics of two-way layouts: the paper's analysis (`torqueskin stats`, `eval`).
//
// Two-way analysis of variance with interaction (fixed effects), on raw samples or on cell statistics.
//
// Sums of squares are Type III (effect / sum-to-zero coding): each main effect tests equality of the
// unweighted marginal means (the mean of a level's cell means), the interaction tests the
// interaction contrasts. With every cell non-empty these follow exactly from the cells' n, mean and
// SD, so one implementation serves raw samples and published tables alike. With equal n per cell,
// Types I, II and III coincide with the textbook balanced formulas.
//
// Scheffé's post hoc test for all pairwise differences of a factor's level means, using the ANOVA's
// residual mean square as the error term (as statistics packages do after a factorial ANOVA).
//
// Reading a two-way layout (two factor columns and one numeric value column) from a CSV file with a
// header row. Fields are separated by commas; RFC 4180 quoting ("a,b", "say ""hi""") is understood;
// spaces around fields, CRLF line ends, a UTF-8 byte-order mark and blank lines are tolerated.
//
// Inputs: a CSV path (read_two_way_csv), or raw samples (value[k] with level indices level_a[k],
// level_b[k]; three arrays of one length) → cell_statistics → CellGrid (a×b cells, A-major);
// Outputs: AnovaTable (two_way_anova), marginals, PairwiseComparison lists (scheffe_pairwise).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tsk::stats {

// Count, mean and sample standard deviation (n - 1 in the denominator; NaN when n < 2).
struct Summary {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;
};

// A factor: its name (used in messages and reports) and its level names, in report order.
struct Factor {
  std::string name;
  std::vector<std::string> levels;
};

// The a×b table of cell statistics; cells are stored A-major: cell(i, j) = cells[i * b.levels.size() + j].
struct CellGrid {
  Factor a;
  Factor b;
  std::vector<Summary> cells;
  const Summary& cell(std::size_t i, std::size_t j) const { return cells[i * b.levels.size() + j]; }
};

// Cell statistics of raw samples: level_a[k], level_b[k] index a.levels / b.levels for value[k].
// Two passes per cell (mean, then centred squares) keep the SD accurate for large offsets.
CellGrid cell_statistics(const Factor& a, const Factor& b, const std::vector<std::uint32_t>& level_a,
                         const std::vector<std::uint32_t>& level_b, const std::vector<double>& value);

// Pooled statistics of a group of cells (exact: combines the cells' n, mean and SD).
Summary pool(const std::vector<Summary>& parts);
// Per level of A, per level of B, and over all samples.
std::vector<Summary> marginal_a(const CellGrid& grid);
std::vector<Summary> marginal_b(const CellGrid& grid);
Summary grand_total(const CellGrid& grid);

// One line of the ANOVA table. For the residual F and p are NaN.
struct Effect {
  double ss = 0.0;
  double df = 0.0;
  double ms = 0.0;
  double F = 0.0;
  double p = 1.0;
};

struct AnovaTable {
  Effect a;
  Effect b;
  Effect ab;
  Effect residual;
  std::size_t n = 0;      // total number of samples
  bool balanced = false;  // equal n in every cell
};

// The two-way ANOVA from cell statistics alone (n, mean, SD per cell). Throws tsk::Error when a
// factor has fewer than 2 levels, a cell is empty, no residual degrees of freedom remain (every cell
// has one sample) or the residual variance is zero (F undefined).
AnovaTable two_way_anova(const CellGrid& grid);

// ---- Scheffé post hoc comparisons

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
std::vector<PairwiseComparison> scheffe_pairwise(const std::vector<Summary>& groups, double ms_error, double df_error, double alpha);

// ---- Paired comparison (stats/paired_t_test.cpp)
//
// Two methods measured on the same units (the same vertices): the paired t-test of the differences
// d_k = a_k − b_k. Far more sensitive than a Scheffé contrast of two cell means when, as for
// per-vertex errors, the spread between units dwarfs the difference between the methods (the ANOVA's
// MS_res carries that spread; the paired test cancels it).

struct PairedComparison {
  std::size_t n = 0;
  double mean_a = 0.0;
  double mean_b = 0.0;
  double mean_diff = 0.0;  // mean of a_k − b_k
  double sd_diff = 0.0;    // sample SD of the differences (n − 1)
  double t = 0.0;          // mean_diff / (sd_diff / sqrt(n)), referred to t(n − 1)
  double df = 0.0;         // n − 1
  double p = 1.0;          // two-sided: P(|T| ≥ |t|) = P(F(1, n − 1) ≥ t²)
};

// Throws tsk::Error when the lengths differ, n < 2 or a value is not finite. Identical inputs (all
// differences zero) give t = 0, p = 1; a constant non-zero difference gives t = ±inf, p = 0.
PairedComparison paired_t_test(const std::vector<double>& a, const std::vector<double>& b);

// Holm's step-down adjustment of a family of p-values (same order as given; each ≤ 1): controls the
// family-wise error rate as Bonferroni does, with more power.
std::vector<double> holm_adjusted(const std::vector<double>& p);

// ---- CSV input

// A factor column: its header name, its distinct level names in natural order, and per data row
// the index of that row's level.
struct LevelColumn {
  std::string name;
  std::vector<std::string> levels;
  std::vector<std::uint32_t> index;
};

struct TwoWaySamples {
  LevelColumn a;
  LevelColumn b;
  std::string value_name;
  std::vector<double> value;
};

// Which columns to use, by header name; an empty name takes the default (A, B = the first two
// columns, value = the last one).
struct ColumnChoice {
  std::string factor_a;
  std::string factor_b;
  std::string value;
};

// Throws tsk::Error whose message starts with "<path>: " and names the line and column at fault:
// a file that is missing or not a regular file (tsk::FileError: a FIFO or device is refused, never
// opened), an unreadable or empty file or no header, unknown or ambiguous column, a row with the wrong number
// of fields, an empty factor field, a value that is not a finite number, no data rows.
TwoWaySamples read_two_way_csv(const std::string& path, const ColumnChoice& columns);

// The same layout per channel: when the header's first column is named "channel" (eval's CSV of a
// several-channel model), the factor columns default to the second and third, and the rows are split
// by that column's value, one layout per channel in the order the file first names them (each with
// only the levels it holds). Any other file gives one entry with an empty channel name, exactly
// read_two_way_csv's. Throws as read_two_way_csv, and when a factor or the value is the channel column.
struct ChannelSamples {
  std::string channel;
  TwoWaySamples samples;
};
std::vector<ChannelSamples> read_channel_two_way_csv(const std::string& path, const ColumnChoice& columns);

}  // namespace tsk::stats
