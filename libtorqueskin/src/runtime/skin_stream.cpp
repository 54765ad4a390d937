#include "runtime/skin_stream.h"

#include <algorithm>
#include <cmath>

namespace tsk {

SkinStream make_skin_stream(const MeshGeometry& rig, const std::vector<uint32_t>& sources, const std::vector<uint32_t>& copy_offset,
                            const std::vector<uint32_t>& copy_vertex, const std::vector<Vec3>& normals, std::vector<uint32_t> rows,
                            size_t unit_normals, size_t positions_end) {
  SkinStream s;
  s.row = std::move(rows);
  s.unit_normals = std::min(unit_normals, sources.size());
  s.positions_end = std::max(s.unit_normals, std::min(positions_end, sources.size()));
  s.influence_offset.assign(1, 0);
  for (const uint32_t r : sources) {
    for (uint32_t k = rig.influence_offset[r]; k < rig.influence_offset[r + 1]; ++k) {
      s.influence_joint.push_back(rig.influence_joint[k]);
      s.influence_weight.push_back(rig.influence_weight[k]);
    }
    s.influence_offset.push_back(static_cast<uint32_t>(s.influence_joint.size()));
    s.bind.push_back(rig.positions[r]);
  }
  s.copy_offset = copy_offset;
  s.copy_vertex = copy_vertex;
  for (const uint32_t v : copy_vertex) s.normal.push_back(normals[v]);
  return s;
}

namespace {

template <bool kUnitNormals, bool kPositions>
void skin_range(const SkinStream& s, const std::vector<Mat4>& joint, float* positions, float* normals, float* rows, size_t begin,
                size_t end, double* linear_parts = nullptr) {
  for (size_t i = begin; i < end; ++i) {
    Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
    for (uint32_t k = s.influence_offset[i]; k < s.influence_offset[i + 1]; ++k)
      M += s.influence_weight[k] * joint[s.influence_joint[k]].topRows<3>();
    if (linear_parts)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) linear_parts[9 * (i - begin) + 3 * r + c] = M(r, c);
    const Vec3 p = M.leftCols<3>() * s.bind[i] + M.col(3);
    if (rows)  // x, y, z (the pads are the caller's)
      for (int c = 0; c < 3; ++c) rows[4 * static_cast<size_t>(s.row.empty() ? i : s.row[i]) + c] = static_cast<float>(p[c]);
    for (uint32_t e = s.copy_offset[i]; e < s.copy_offset[i + 1]; ++e) {
      const size_t v = s.copy_vertex[e];
      if (kPositions)
        for (int c = 0; c < 3; ++c) positions[3 * v + c] = static_cast<float>(p[c]);
      if (!normals) continue;
      // The normal by the blended matrix, as engines skin it (not its inverse transpose).
      const Vec3 n = M.leftCols<3>() * s.normal[e];
      if (!kUnitNormals) {
        for (int c = 0; c < 3; ++c) normals[3 * v + c] = static_cast<float>(n[c]);
        continue;
      }
      const double len2 = n.squaredNorm();
      const Vec3 u = len2 > 0.0 ? Vec3(n / std::sqrt(len2)) : Vec3(0.0, 0.0, 1.0);
      for (int c = 0; c < 3; ++c) normals[3 * v + c] = static_cast<float>(u[c]);
    }
  }
}

}  // namespace

void skin_stream(const SkinStream& s, const std::vector<Mat4>& joint, float* positions, float* normals, float* rows, double* linear_parts) {
  const size_t count = s.influence_offset.size() - 1, positions_end = std::max(s.unit_normals, std::min(s.positions_end, count));
  skin_range<true, true>(s, joint, positions, normals, rows, 0, s.unit_normals);
  skin_range<false, true>(s, joint, positions, normals, rows, s.unit_normals, positions_end);
  skin_range<false, false>(s, joint, positions, normals, rows, positions_end, count, linear_parts);
}

}  // namespace tsk
