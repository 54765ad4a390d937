#include "stats/paired_t_test.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "stats/f_distribution.h"

namespace tsk::stats {

PairedComparison paired_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw Error("paired t-test: the two samples have different lengths (" + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                ")");
  const std::size_t n = a.size();
  if (n < 2) throw Error("paired t-test: needs at least 2 pairs (got " + std::to_string(n) + ")");
  PairedComparison c;
  c.n = n;
  double sum_a = 0.0, sum_b = 0.0, sum_d = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k])) throw Error("paired t-test: pair " + std::to_string(k) + " is not finite");
    sum_a += a[k];
    sum_b += b[k];
    sum_d += a[k] - b[k];
  }
  const double nd = static_cast<double>(n);
  c.mean_a = sum_a / nd;
  c.mean_b = sum_b / nd;
  c.mean_diff = sum_d / nd;
  // Centred second pass: the differences are tiny next to the errors themselves.
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = (a[k] - b[k]) - c.mean_diff;
    ss += e * e;
  }
  c.df = nd - 1.0;
  c.sd_diff = std::sqrt(ss / c.df);
  if (c.sd_diff == 0.0) {
    c.t = c.mean_diff == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), c.mean_diff);
    c.p = c.mean_diff == 0.0 ? 1.0 : 0.0;
    return c;
  }
  c.t = c.mean_diff / (c.sd_diff / std::sqrt(nd));
  c.p = f_sf(c.t * c.t, 1.0, c.df);
  return c;
}

std::vector<double> holm_adjusted(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  std::vector<double> out(p.size());
  double running = 0.0;  // adjusted p-values never decrease along the sorted order
  for (std::size_t r = 0; r < order.size(); ++r) {
    running = std::max(running, std::min(1.0, static_cast<double>(p.size() - r) * p[order[r]]));
    out[order[r]] = running;
  }
  return out;
}

}  // namespace tsk::stats
