#include "reattach/position_match.h"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace tsk {

namespace {

struct Cell {
  int64_t x, y, z;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct CellHash {
  size_t operator()(const Cell& c) const {
    const uint64_t h =
        static_cast<uint64_t>(c.x) * 73856093u ^ static_cast<uint64_t>(c.y) * 19349663u ^ static_cast<uint64_t>(c.z) * 83492791u;
    return static_cast<size_t>(h);
  }
};

// Cell of a point; coordinates far outside any mesh's range saturate instead of overflowing.
Cell cell_of(const Vec3& p, double size) {
  auto axis = [size](double v) {
    const double c = std::floor(v / size);
    return static_cast<int64_t>(std::max(-4e18, std::min(4e18, c)));
  };
  return {axis(p.x()), axis(p.y()), axis(p.z())};
}

}  // namespace

PositionMatch match_positions(const std::vector<Vec3>& reference, const std::vector<Vec3>& query, double tolerance) {
  PositionMatch out;
  out.match.assign(query.size(), PositionMatch::kNone);
  out.distance.assign(query.size(), std::numeric_limits<double>::infinity());
  out.hits.assign(reference.size(), 0);
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return out;
  std::unordered_map<Cell, std::vector<uint32_t>, CellHash> grid;
  grid.reserve(reference.size());
  for (size_t r = 0; r < reference.size(); ++r) grid[cell_of(reference[r], tolerance)].push_back(static_cast<uint32_t>(r));
  for (size_t q = 0; q < query.size(); ++q) {
    const Vec3& p = query[q];
    if (!p.allFinite()) continue;
    const Cell c = cell_of(p, tolerance);
    int within = 0;
    double best = std::numeric_limits<double>::infinity();
    int64_t best_r = -1;
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (uint32_t r : it->second) {
            const double d = (reference[r] - p).norm();
            if (d <= tolerance) ++within;
            if (d < best || (d == best && static_cast<int64_t>(r) < best_r)) {
              best = d;
              best_r = r;
            }
          }
        }
    out.distance[q] = best;
    if (within >= 2) ++out.ambiguous;
    if (best_r >= 0 && best <= tolerance) {
      out.match[q] = static_cast<int32_t>(best_r);
      ++out.hits[best_r];
    }
  }
  return out;
}

}  // namespace tsk
