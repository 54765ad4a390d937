// The example design of the multi-channel samples (`synth makehuman --body`): every example sets
// several joints' angles and torques at once, and a fitter can only tell the channels apart when
// those settings are not correlated over the examples. A Latin hypercube gives each column (one
// channel's angle, one channel's torque) every level exactly once, so each column meets its minimum
// and maximum and is spread evenly; the columns' permutations are then improved by swaps that
// lower the sum of squared correlations between columns (Morris & Mitchell 1995's exchange idea,
// with a correlation criterion as in Iman & Conover 1982 / Owen 1994).
//
// Deterministic to the bit: the permutations come from splitmix64 and the criterion is computed in
// integers (a permutation of the levels 0..n−1 has a fixed mean, so the Pearson correlation of two
// columns is their centred integer dot product over a constant).
#pragma once
#include <cstdint>
#include <vector>

namespace tsk::synth {

// `columns` permutations of the levels 0..rows−1 (design[c][i] = level of column c in row i), after
// `swaps` proposed exchanges (each keeps a column a permutation; accepted when the sum of squared
// correlations with the other columns falls). Throws tsk::Error unless 2 ≤ rows ≤ 1000 and columns ≥ 1.
std::vector<std::vector<int>> decorrelated_latin_hypercube(int rows, int columns, uint64_t seed, int swaps);

// Pearson correlation of two equally long columns (0 when either is constant).
double correlation(const std::vector<double>& a, const std::vector<double>& b);

// The largest |correlation| over all pairs of `columns` (0 for fewer than two).
double max_abs_correlation(const std::vector<std::vector<double>>& columns);

}  // namespace tsk::synth
