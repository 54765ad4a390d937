// Matching points to a reference point set by position (`torqueskin reattach`): each query point
// gets the nearest reference point within a tolerance, found through a uniform grid hash with cells
// of the tolerance's size (27 cells per query, O(n) for a surface's vertices).
#pragma once
#include <torqueskin/types.h>

#include <cstdint>
#include <vector>

namespace tsk {

struct PositionMatch {
  static constexpr int32_t kNone = -1;
  std::vector<int32_t> match;    // per query: the nearest reference point within the tolerance, or kNone
  std::vector<double> distance;  // per query: its distance (the nearest one's, matched or not; +inf when none is near)
  size_t ambiguous = 0;          // queries with two or more reference points within the tolerance
  std::vector<uint32_t> hits;    // per reference point: how many queries matched it
};

// `reference` (R points), `query` (Q points), tolerance > 0 in the points' units. Ties go to the lower
// reference index, so the result is deterministic. Allocates O(R + Q).
PositionMatch match_positions(const std::vector<Vec3>& reference, const std::vector<Vec3>& query, double tolerance);

}  // namespace tsk
