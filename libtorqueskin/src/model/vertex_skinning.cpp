#include "model/vertex_skinning.h"

#include <cmath>

namespace tsk {

Mat3 skinning_linear_part(const MeshGeometry& g, const Mat4* jm, uint32_t v) {
  Mat3 m = Mat3::Zero();
  for (uint32_t i = g.influence_offset[v]; i < g.influence_offset[v + 1]; ++i)
    m += g.influence_weight[i] * jm[g.influence_joint[i]].topLeftCorner<3, 3>();
  return m;
}

bool skinning_invertible(const Mat3& l) {
  const double scale = l.cwiseAbs().maxCoeff();
  const double det = l.determinant();
  return std::isfinite(det) && scale > 0.0 && std::abs(det) > 1e-12 * scale * scale * scale;
}

}  // namespace tsk
