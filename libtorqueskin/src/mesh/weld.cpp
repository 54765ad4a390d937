#include "mesh/weld.h"

#include <cmath>
#include <map>
#include <tuple>

namespace tsk {

WeldedMesh weld_vertices(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, double tolerance_relative) {
  WeldedMesh w;
  const size_t n = positions.size();
  w.weld_map.assign(n, 0);
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = n ? (hi - lo).norm() : 0.0;
  const double tol = std::max(tolerance_relative * diag, 1e-300);
  // Cells of size 2·tol: two points within tol lie in the same or an adjacent cell.
  const double cell = 2.0 * tol;
  using Key = std::tuple<long long, long long, long long>;
  std::map<Key, std::vector<uint32_t>> grid;  // ordered map: deterministic, and n is moderate
  auto key_of = [&](const Vec3& p) {
    return Key{static_cast<long long>(std::floor((p.x() - lo.x()) / cell)), static_cast<long long>(std::floor((p.y() - lo.y()) / cell)),
               static_cast<long long>(std::floor((p.z() - lo.z()) / cell))};
  };
  for (size_t i = 0; i < n; ++i) {
    const Key k = key_of(positions[i]);
    int64_t found = -1;
    for (long long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(Key{std::get<0>(k) + dx, std::get<1>(k) + dy, std::get<2>(k) + dz});
          if (it == grid.end()) continue;
          for (uint32_t wv : it->second)
            if ((positions[w.representative[wv]] - positions[i]).norm() <= tol) {
              found = wv;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int64_t>(w.representative.size());
      w.representative.push_back(static_cast<uint32_t>(i));
      grid[k].push_back(static_cast<uint32_t>(found));
    }
    w.weld_map[i] = static_cast<uint32_t>(found);
  }
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    const Triangle wt{w.weld_map[tri[0]], w.weld_map[tri[1]], w.weld_map[tri[2]]};
    if (wt[0] == wt[1] || wt[1] == wt[2] || wt[0] == wt[2]) {
      ++w.collapsed_triangles;
      continue;
    }
    w.triangles.push_back(wt);
    w.source_triangle.push_back(static_cast<uint32_t>(t));
  }
  return w;
}

}  // namespace tsk
