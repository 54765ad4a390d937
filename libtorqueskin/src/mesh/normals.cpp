#include "mesh/normals.h"

namespace tsk {

void vertex_normals(const Vec3* p, size_t n, const std::vector<Triangle>& triangles, Vec3* out) {
  for (size_t i = 0; i < n; ++i) out[i].setZero();
  for (const Triangle& t : triangles) {
    const Vec3 fn = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);  // length = 2 × area: area weighting
    out[t[0]] += fn;
    out[t[1]] += fn;
    out[t[2]] += fn;
  }
  for (size_t i = 0; i < n; ++i) {
    const double len = out[i].norm();
    out[i] = len > 0 ? Vec3(out[i] / len) : Vec3(0, 0, 1);
  }
}

}  // namespace tsk
