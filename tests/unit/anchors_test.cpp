// Anchor selection and free-region dilation (Wang et al. 2007 §5; docs/method.md §8 change 1), on small
// hand-made meshes whose expected anchor sets are worked out by hand.
#include "fit/anchors.h"

#include <gtest/gtest.h>

namespace tsk {
namespace {

using Triangles = std::vector<std::array<uint32_t, 3>>;

// Component A: a strip of four triangles over vertices 0..5 (0 1 2 on top, 3 4 5 below).
// Component B: two triangles over vertices 6..9. Vertex 10 is in no triangle.
const Triangles kTwoComponents = {{0, 1, 3}, {1, 4, 3}, {1, 2, 4}, {2, 5, 4}, {6, 7, 8}, {7, 9, 8}};
const std::vector<double> kErrors = {0.0, 0.005, 0.5, 0.02, 1.0, 0.3, 0.8, 0.6, 0.7, 0.9, 0.4};

TEST(Anchors, ThresholdAndPerComponentMinimum) {
  // Threshold 0.01 · max (1.0) anchors 0 and 1 in A and nothing in B; the minimum of 3 adds A's next
  // lowest (3) and B's three lowest (7, 8, 6). The isolated vertex 10 is an anchor.
  const std::vector<uint8_t> anchor = select_anchors(kErrors, kTwoComponents, 0.01, 3);
  const std::vector<uint8_t> expected = {1, 1, 0, 1, 0, 0, 1, 1, 1, 0, 1};
  EXPECT_EQ(anchor, expected);
}

TEST(Anchors, MinimumOfOneAddsOnlyToComponentsWithout) {
  const std::vector<uint8_t> anchor = select_anchors(kErrors, kTwoComponents, 0.01, 1);
  const std::vector<uint8_t> expected = {1, 1, 0, 0, 0, 0, 0, 1, 0, 0, 1};
  EXPECT_EQ(anchor, expected);
}

TEST(Anchors, ThresholdIsRelativeToLargestError) {
  std::vector<double> scaled = kErrors;
  for (double& e : scaled) e *= 1000.0;  // units must not matter
  EXPECT_EQ(select_anchors(scaled, kTwoComponents, 0.01, 1), select_anchors(kErrors, kTwoComponents, 0.01, 1));
  // A larger threshold (0.65 · 1.0) anchors 0, 1, 2, 3, 5 in A and 6, 7 in B (0.8 > 0.65: 6 stays free).
  const std::vector<uint8_t> expected = {1, 1, 1, 1, 0, 1, 0, 1, 0, 0, 1};
  EXPECT_EQ(select_anchors(kErrors, kTwoComponents, 0.65, 1), expected);
}

TEST(Anchors, SmallComponentIsFullyAnchoredAndTiesBreakByIndex) {
  // B has 4 vertices; asking for 5 anchors anchors all of them, and no more exist to add.
  const std::vector<uint8_t> anchor = select_anchors(kErrors, kTwoComponents, 0.0, 5);
  for (int v = 6; v <= 9; ++v) EXPECT_EQ(anchor[v], 1) << "vertex " << v;
  // Equal errors: the lower index wins, so the result does not depend on hashing or sort stability.
  const std::vector<double> flat(11, 1.0);
  std::vector<double> one_low = flat;
  one_low[4] = 0.0;
  const std::vector<uint8_t> ties = select_anchors(one_low, kTwoComponents, 0.0, 2);
  const std::vector<uint8_t> expected = {1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 1};
  EXPECT_EQ(ties, expected);
}

TEST(Anchors, ZeroErrorsAnchorEverything) {
  const std::vector<uint8_t> anchor = select_anchors(std::vector<double>(11, 0.0), kTwoComponents, 0.01, 3);
  EXPECT_EQ(anchor, std::vector<uint8_t>(11, 1));
}

TEST(Anchors, InvalidInputsThrow) {
  EXPECT_THROW(select_anchors({0.0, 1.0}, {{0, 1, 2}}, 0.01), Error);  // vertex 2 out of range
  EXPECT_THROW(select_anchors(kErrors, kTwoComponents, -0.1), Error);
  EXPECT_THROW(select_anchors(kErrors, kTwoComponents, 0.01, 0), Error);
  std::vector<double> nan_errors = kErrors;
  nan_errors[3] = std::nan("");
  EXPECT_THROW(select_anchors(nan_errors, kTwoComponents, 0.01), Error);
  std::vector<uint8_t> anchor(2, 1);
  EXPECT_THROW(dilate_free_region(anchor, {{0, 1, 2}}, 1), Error);
  anchor.assign(11, 1);
  EXPECT_THROW(dilate_free_region(anchor, kTwoComponents, -1), Error);
}

// A strip of eight triangles: top row 0..4, bottom row 5..9, column i = {i, i+5}; plus a separate
// triangle 10, 11, 12 and an isolated vertex 13.
const Triangles kStrip = {{0, 1, 5}, {1, 6, 5}, {1, 2, 6}, {2, 7, 6}, {2, 3, 7}, {3, 8, 7}, {3, 4, 8}, {4, 9, 8}, {10, 11, 12}};

TEST(Anchors, DilationGrowsOneRingPerStep) {
  // Columns 3 and 4 free. Ring 1 frees column 2 (its triangles touch column 3), ring 2 column 1.
  const std::vector<uint8_t> start = {1, 1, 1, 0, 0, 1, 1, 1, 0, 0, 1, 1, 1, 0};
  std::vector<uint8_t> anchor = start;
  dilate_free_region(anchor, kStrip, 0);
  EXPECT_EQ(anchor, start);
  dilate_free_region(anchor, kStrip, 1);
  EXPECT_EQ(anchor, (std::vector<uint8_t>{1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 1, 1, 0}));
  anchor = start;
  dilate_free_region(anchor, kStrip, 2);
  EXPECT_EQ(anchor, (std::vector<uint8_t>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 0}));
}

TEST(Anchors, DilationNeverFreesAWholeComponent) {
  // Ring 3 would free column 0 too: the strip keeps the anchors it had after ring 2, and more
  // rings change nothing. The fully anchored triangle and the isolated free vertex are untouched.
  const std::vector<uint8_t> start = {1, 1, 1, 0, 0, 1, 1, 1, 0, 0, 1, 1, 1, 0};
  const std::vector<uint8_t> after_two = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 0};
  for (const int rings : {3, 4, 10}) {
    std::vector<uint8_t> anchor = start;
    dilate_free_region(anchor, kStrip, rings);
    EXPECT_EQ(anchor, after_two) << "rings " << rings;
  }
}

TEST(Anchors, SelectThenDilateKeepsEveryComponentAnchored) {
  const std::vector<double> errors = {0.0, 0.001, 0.2, 0.6, 1.0, 0.002, 0.003, 0.3, 0.7, 0.9, 0.5, 0.6, 0.7, 0.0};
  std::vector<uint8_t> anchor = select_anchors(errors, kStrip, 0.01, 3);
  EXPECT_EQ(anchor, (std::vector<uint8_t>{1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 1, 1, 1}));
  dilate_free_region(anchor, kStrip, 5);
  int strip_anchors = 0;
  for (int v = 0; v < 10; ++v) strip_anchors += anchor[v];
  EXPECT_GE(strip_anchors, 1);
  EXPECT_EQ(anchor[10] + anchor[11] + anchor[12], 3);  // freeing would leave none: kept
  EXPECT_EQ(anchor[13], 1);
}

}  // namespace
}  // namespace tsk
