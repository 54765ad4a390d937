#include "synth/channel_design.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace tsk::synth {

namespace {

// splitmix64 (Steele, Lea, Flood 2014): a fixed sequence for a seed on every platform, unlike the
// standard library's distributions.
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // In [0, n): the modulo bias (below 2^-50 here) does not matter for a design, the fixed sequence does.
  int below(int n) { return int(next() % uint64_t(n)); }
};

}  // namespace

std::vector<std::vector<int>> decorrelated_latin_hypercube(int rows, int columns, uint64_t seed, int swaps) {
  if (rows < 2 || rows > 1000 || columns < 1) throw Error("design: a Latin hypercube needs 2 to 1000 rows and at least 1 column");
  SplitMix64 rng{seed};
  const size_t n_rows = static_cast<size_t>(rows), n_cols = static_cast<size_t>(columns);
  std::vector<std::vector<int>> design(n_cols, std::vector<int>(n_rows));
  // Centred levels 2k − (n − 1): integers with zero mean, so a column pair's dot product is n − 1
  // times its covariance (the same scale for every pair).
  std::vector<std::vector<int64_t>> c(n_cols, std::vector<int64_t>(n_rows));
  for (int col = 0; col < columns; ++col) {
    auto& d = design[size_t(col)];
    for (int i = 0; i < rows; ++i) d[size_t(i)] = i;
    for (int i = rows - 1; i > 0; --i) std::swap(d[size_t(i)], d[size_t(rng.below(i + 1))]);  // Fisher–Yates
    for (int i = 0; i < rows; ++i) c[size_t(col)][size_t(i)] = 2 * int64_t(d[size_t(i)]) - (rows - 1);
  }
  // dot[a][b] = Σ_i c_a[i] c_b[i]
  std::vector<std::vector<int64_t>> dot(n_cols, std::vector<int64_t>(n_cols, 0));
  for (int a = 0; a < columns; ++a)
    for (int b = 0; b < columns; ++b)
      for (int i = 0; i < rows; ++i) dot[size_t(a)][size_t(b)] += c[size_t(a)][size_t(i)] * c[size_t(b)][size_t(i)];
  if (columns < 2) return design;
  std::vector<int64_t> delta(n_cols);
  for (int s = 0; s < swaps; ++s) {
    const int a = rng.below(columns), i = rng.below(rows), j = rng.below(rows);
    if (i == j) continue;
    auto& ca = c[size_t(a)];
    // Swapping rows i and j of column a changes dot[a][b] by (c_a[j] − c_a[i]) (c_b[i] − c_b[j]).
    // |dot| ≤ n³, so its square stays within int64 for n ≤ 1000.
    int64_t change = 0;
    for (int b = 0; b < columns; ++b) {
      if (b == a) continue;
      const auto& cb = c[size_t(b)];
      delta[size_t(b)] = (ca[size_t(j)] - ca[size_t(i)]) * (cb[size_t(i)] - cb[size_t(j)]);
      const int64_t now = dot[size_t(a)][size_t(b)], next = now + delta[size_t(b)];
      change += next * next - now * now;
    }
    if (change >= 0) continue;
    std::swap(ca[size_t(i)], ca[size_t(j)]);
    std::swap(design[size_t(a)][size_t(i)], design[size_t(a)][size_t(j)]);
    for (int b = 0; b < columns; ++b) {
      if (b == a) continue;
      dot[size_t(a)][size_t(b)] += delta[size_t(b)];
      dot[size_t(b)][size_t(a)] = dot[size_t(a)][size_t(b)];
    }
  }
  return design;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  if (n != b.size() || n < 2) throw Error("design: correlation of columns of different or too short lengths");
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= double(n);
  mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

double max_abs_correlation(const std::vector<std::vector<double>>& columns) {
  double m = 0;
  for (size_t a = 0; a < columns.size(); ++a)
    for (size_t b = a + 1; b < columns.size(); ++b) m = std::max(m, std::abs(correlation(columns[a], columns[b])));
  return m;
}

}  // namespace tsk::synth
