#include "stats/anova.h"

#include <torqueskin/types.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "stats/f_distribution.h"

namespace tsk::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// (n - 1) s², the within-group sum of squares a Summary stands for (0 for a single sample).
double within_ss(const Summary& s) { return s.n > 1 ? double(s.n - 1) * s.sd * s.sd : 0.0; }

Effect make_effect(double ss, double df, double ms_residual, double df_residual) {
  Effect e;
  e.ss = ss;
  e.df = df;
  e.ms = ss / df;
  e.F = e.ms / ms_residual;
  e.p = f_sf(e.F, df, df_residual);
  return e;
}

// Type III main effect of the row factor of a (rows × cols) table given as a lookup: the unweighted
// row means m_i = mean_j(cell means) are independent with variance σ²·w_i, w_i = Σ_j (1/n_ij) / cols²,
// so the hypothesis "all m_i equal" has SS = Σ_i (m_i − m̄)² / w_i with m̄ their 1/w-weighted mean.
template <class CellAt>
double type3_main_ss(std::size_t rows, std::size_t cols, CellAt cell_at) {
  std::vector<double> m(rows), w(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    double sum = 0.0, inv_n = 0.0;
    for (std::size_t j = 0; j < cols; ++j) {
      const Summary& c = cell_at(i, j);
      sum += c.mean;
      inv_n += 1.0 / double(c.n);
    }
    m[i] = sum / double(cols);
    w[i] = inv_n / (double(cols) * double(cols));
  }
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < rows; ++i) {
    num += m[i] / w[i];
    den += 1.0 / w[i];
  }
  const double centre = num / den;
  double ss = 0.0;
  for (std::size_t i = 0; i < rows; ++i) ss += (m[i] - centre) * (m[i] - centre) / w[i];
  return ss;
}

// Interaction SS = SS(AB | A, B): the n-weighted squared distance of the cell means from the best
// additive fit μ_ij = α_i + β_j (β_0 = 0), solved from its (a + b − 1)-square normal equations.
// The cell means are centred first so the solve works on differences, not on a large common offset.
double interaction_ss(const CellGrid& g, double centre) {
  const std::size_t na = g.a.levels.size(), nb = g.b.levels.size();
  const Eigen::Index p = Eigen::Index(na + nb - 1);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const Summary& c = g.cell(i, j);
      const double n = double(c.n), y = c.mean - centre;
      const Eigen::Index ai = Eigen::Index(i);
      normal(ai, ai) += n;
      rhs(ai) += n * y;
      if (j > 0) {
        const Eigen::Index bj = Eigen::Index(na + j - 1);
        normal(bj, bj) += n;
        normal(ai, bj) += n;
        normal(bj, ai) += n;
        rhs(bj) += n * y;
      }
    }
  }
  const Eigen::VectorXd coef = normal.ldlt().solve(rhs);
  double ss = 0.0;
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const Summary& c = g.cell(i, j);
      const double fit = coef(Eigen::Index(i)) + (j > 0 ? coef(Eigen::Index(na + j - 1)) : 0.0);
      const double r = (c.mean - centre) - fit;
      ss += double(c.n) * r * r;
    }
  }
  return ss;
}

// The interaction fit is a dense (a + b - 1)-square solve; far more levels than this means a
// measurement column was probably named as a factor.
void check_size(const Factor& a, const Factor& b) {
  constexpr std::size_t kMaxLevels = 4000;
  if (a.levels.size() + b.levels.size() > kMaxLevels)
    throw Error("factors '" + a.name + "' (" + std::to_string(a.levels.size()) + " levels) and '" + b.name + "' (" +
                std::to_string(b.levels.size()) + " levels) have more than " + std::to_string(kMaxLevels) +
                " levels together; is a measurement column named as a factor?");
}

}  // namespace

CellGrid cell_statistics(const Factor& a, const Factor& b, const std::vector<std::uint32_t>& level_a,
                         const std::vector<std::uint32_t>& level_b, const std::vector<double>& value) {
  if (level_a.size() != value.size() || level_b.size() != value.size())
    throw Error("cell statistics: the level index arrays and the values differ in length");
  check_size(a, b);
  CellGrid g;
  g.a = a;
  g.b = b;
  const std::size_t na = a.levels.size(), nb = b.levels.size(), cells = na * nb;
  std::vector<double> sum(cells, 0.0), dev(cells, 0.0), dev2(cells, 0.0);
  std::vector<std::size_t> count(cells, 0);
  std::vector<std::uint32_t> cell_of(value.size());
  for (std::size_t k = 0; k < value.size(); ++k) {
    if (level_a[k] >= na || level_b[k] >= nb)
      throw Error("cell statistics: sample " + std::to_string(k) + " has a level index out of range");
    const std::size_t c = std::size_t(level_a[k]) * nb + level_b[k];
    cell_of[k] = std::uint32_t(c);
    sum[c] += value[k];
    ++count[c];
  }
  std::vector<double> mean(cells, 0.0);
  for (std::size_t c = 0; c < cells; ++c)
    if (count[c] > 0) mean[c] = sum[c] / double(count[c]);
  for (std::size_t k = 0; k < value.size(); ++k) {
    const std::size_t c = cell_of[k];
    const double d = value[k] - mean[c];
    dev[c] += d;
    dev2[c] += d * d;
  }
  g.cells.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    Summary& s = g.cells[c];
    s.n = count[c];
    if (s.n == 0) continue;
    const double n = double(s.n);
    // The centred pass's own rounding (Σd ≠ 0) is corrected for, as in the two-pass algorithm.
    s.mean = mean[c] + dev[c] / n;
    s.sd = s.n > 1 ? std::sqrt(std::max(0.0, (dev2[c] - dev[c] * dev[c] / n) / (n - 1.0))) : kNaN;
  }
  return g;
}

Summary pool(const std::vector<Summary>& parts) {
  Summary out;
  double weighted = 0.0;
  for (const Summary& s : parts) {
    out.n += s.n;
    weighted += double(s.n) * s.mean;
  }
  if (out.n == 0) {
    out.sd = kNaN;
    return out;
  }
  out.mean = weighted / double(out.n);
  double ss = 0.0;
  for (const Summary& s : parts) {
    if (s.n == 0) continue;
    ss += within_ss(s) + double(s.n) * (s.mean - out.mean) * (s.mean - out.mean);
  }
  out.sd = out.n > 1 ? std::sqrt(ss / double(out.n - 1)) : kNaN;
  return out;
}

std::vector<Summary> marginal_a(const CellGrid& g) {
  std::vector<Summary> out;
  for (std::size_t i = 0; i < g.a.levels.size(); ++i) {
    std::vector<Summary> parts;
    for (std::size_t j = 0; j < g.b.levels.size(); ++j) parts.push_back(g.cell(i, j));
    out.push_back(pool(parts));
  }
  return out;
}

std::vector<Summary> marginal_b(const CellGrid& g) {
  std::vector<Summary> out;
  for (std::size_t j = 0; j < g.b.levels.size(); ++j) {
    std::vector<Summary> parts;
    for (std::size_t i = 0; i < g.a.levels.size(); ++i) parts.push_back(g.cell(i, j));
    out.push_back(pool(parts));
  }
  return out;
}

Summary grand_total(const CellGrid& g) { return pool(g.cells); }

AnovaTable two_way_anova(const CellGrid& g) {
  const std::size_t na = g.a.levels.size(), nb = g.b.levels.size();
  for (const Factor* f : {&g.a, &g.b}) {
    if (f->levels.size() < 2)
      throw Error("factor '" + f->name + "' has " + std::to_string(f->levels.size()) +
                  (f->levels.size() == 1 ? " level ('" + f->levels[0] + "')" : " levels") +
                  "; a two-way ANOVA needs at least 2 levels per factor");
  }
  check_size(g.a, g.b);
  if (g.cells.size() != na * nb) throw Error("two-way ANOVA: the cell table does not match the factors' levels");
  AnovaTable t;
  double ss_within = 0.0;
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const Summary& c = g.cell(i, j);
      if (c.n == 0)
        throw Error("no samples have " + g.a.name + "=" + g.a.levels[i] + " and " + g.b.name + "=" + g.b.levels[j] +
                    "; the two-way ANOVA with interaction needs at least one sample in every cell");
      if (c.n > 1 && !std::isfinite(c.sd))
        throw Error("the cell " + g.a.name + "=" + g.a.levels[i] + ", " + g.b.name + "=" + g.b.levels[j] +
                    " has a non-finite standard deviation");
      t.n += c.n;
      ss_within += within_ss(c);
    }
  }
  t.balanced = true;
  for (const Summary& c : g.cells) t.balanced = t.balanced && c.n == g.cells[0].n;

  const double df_residual = double(t.n) - double(na * nb);
  if (df_residual < 1.0)
    throw Error(
        "every cell has a single sample, so no residual degrees of freedom remain; the ANOVA with "
        "interaction needs at least one cell with 2 or more samples");
  t.residual.ss = ss_within;
  t.residual.df = df_residual;
  t.residual.ms = ss_within / df_residual;
  t.residual.F = kNaN;
  t.residual.p = kNaN;
  if (!(t.residual.ms > 0.0))
    throw Error(
        "the residual variance is zero (all samples within each cell are equal), so the F tests are "
        "undefined");

  const double ss_a = type3_main_ss(na, nb, [&](std::size_t i, std::size_t j) -> const Summary& { return g.cell(i, j); });
  const double ss_b = type3_main_ss(nb, na, [&](std::size_t j, std::size_t i) -> const Summary& { return g.cell(i, j); });
  double centre = 0.0;
  for (const Summary& c : g.cells) centre += c.mean;
  centre /= double(g.cells.size());
  const double ss_ab = interaction_ss(g, centre);

  t.a = make_effect(ss_a, double(na - 1), t.residual.ms, df_residual);
  t.b = make_effect(ss_b, double(nb - 1), t.residual.ms, df_residual);
  t.ab = make_effect(ss_ab, double((na - 1) * (nb - 1)), t.residual.ms, df_residual);
  return t;
}

}  // namespace tsk::stats
