// Two-way analysis of variance with interaction (fixed effects), on raw samples or on cell statistics.
//
// Sums of squares are Type III (effect / sum-to-zero coding): each main effect tests equality of the
// unweighted marginal means (the mean of a level's cell means), the interaction tests the
// interaction contrasts. With every cell non-empty these follow exactly from the cells' n, mean and
// SD, so one implementation serves raw samples and published tables alike. With equal n per cell,
// Types I, II and III coincide with the textbook balanced formulas.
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

}  // namespace tsk::stats
