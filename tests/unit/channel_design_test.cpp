// The multi-channel samples' example design (synth/channel_design.h): a Latin hypercube whose columns
// are permutations of the levels, decorrelated by swaps, the same for the same seed.
#include <gtest/gtest.h>
#include <torqueskin/types.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "synth/channel_design.h"

using namespace tsk;
using namespace tsk::synth;

namespace {

std::vector<std::vector<double>> as_doubles(const std::vector<std::vector<int>>& d) {
  std::vector<std::vector<double>> out;
  for (const auto& c : d) out.emplace_back(c.begin(), c.end());
  return out;
}

}  // namespace

TEST(ChannelDesign, EveryColumnTakesEveryLevelOnce) {
  const auto d = decorrelated_latin_hypercube(60, 16, 15, 100000);
  ASSERT_EQ(d.size(), 16u);
  std::vector<int> levels(60);
  std::iota(levels.begin(), levels.end(), 0);
  for (auto c : d) {
    ASSERT_EQ(c.size(), 60u);
    std::sort(c.begin(), c.end());
    EXPECT_EQ(c, levels);
  }
}

TEST(ChannelDesign, SwapsDecorrelateTheColumns) {
  const double before = max_abs_correlation(as_doubles(decorrelated_latin_hypercube(60, 16, 15, 0)));
  const double after = max_abs_correlation(as_doubles(decorrelated_latin_hypercube(60, 16, 15, 400 * 60 * 16)));
  EXPECT_GT(before, 0.2);  // a random Latin hypercube of 16 columns: 0.32 for this seed
  EXPECT_LT(after, 0.02);
  // Twenty rows (the held-out set) too.
  EXPECT_LT(max_abs_correlation(as_doubles(decorrelated_latin_hypercube(20, 16, 1015, 400 * 20 * 16))), 0.1);
}

TEST(ChannelDesign, SameSeedSameDesignOtherSeedAnother) {
  EXPECT_EQ(decorrelated_latin_hypercube(30, 6, 7, 5000), decorrelated_latin_hypercube(30, 6, 7, 5000));
  EXPECT_NE(decorrelated_latin_hypercube(30, 6, 7, 5000), decorrelated_latin_hypercube(30, 6, 8, 5000));
}

TEST(ChannelDesign, Correlation) {
  EXPECT_NEAR(correlation({1, 2, 3, 4}, {2, 4, 6, 8}), 1.0, 1e-15);
  EXPECT_NEAR(correlation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-15);
  EXPECT_EQ(correlation({1, 1, 1}, {1, 2, 3}), 0.0);
  EXPECT_NEAR(max_abs_correlation({{1, 2, 3, 4}, {1, 3, 2, 4}, {4, 3, 2, 1}}), 1.0, 1e-15);
  EXPECT_THROW(correlation({1, 2}, {1, 2, 3}), Error);
}

TEST(ChannelDesign, RefusesSizesItCannotBuild) {
  EXPECT_THROW(decorrelated_latin_hypercube(1, 4, 0, 10), Error);
  EXPECT_THROW(decorrelated_latin_hypercube(1001, 4, 0, 10), Error);
  EXPECT_THROW(decorrelated_latin_hypercube(10, 0, 0, 10), Error);
}
