#include "stats/scheffe.h"

#include <torqueskin/types.h>

#include "stats/f_distribution.h"

namespace tsk::stats {

std::vector<PairwiseComparison> scheffe_pairwise(const std::vector<Summary>& groups, double ms_error, double df_error, double alpha) {
  const std::size_t k = groups.size();
  if (k < 2) throw Error("Scheffe test: needs at least 2 groups");
  if (!(ms_error > 0.0) || !(df_error > 0.0)) throw Error("Scheffe test: the error mean square and df must be positive");
  for (const Summary& g : groups)
    if (g.n == 0) throw Error("Scheffe test: a group has no samples");
  const double df_effect = double(k - 1);
  std::vector<PairwiseComparison> out;
  out.reserve(k * (k - 1) / 2);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      PairwiseComparison c;
      c.i = i;
      c.j = j;
      c.mean_i = groups[i].mean;
      c.mean_j = groups[j].mean;
      c.mean_diff = c.mean_i - c.mean_j;
      const double var = ms_error * (1.0 / double(groups[i].n) + 1.0 / double(groups[j].n));
      c.F = c.mean_diff * c.mean_diff / (df_effect * var);
      c.p = f_sf(c.F, df_effect, df_error);
      c.significant = c.p < alpha;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace tsk::stats
