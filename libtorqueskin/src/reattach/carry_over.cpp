#include "reattach/carry_over.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "fit/poisson.h"
#include "model/deformation_gradient.h"

namespace tsk {

namespace {

float to_float(double v) { return static_cast<float>(v); }

// Each channel lists its triangles by position in active_triangles (ascending), with one 9×F delta
// block per listed triangle: the positions follow the rewritten mesh's order, and the blocks with them.
void carry_over_channels(const TorqueModel& old, const std::vector<uint32_t>& new_position, TorqueModel& m) {
  const size_t block = 9 * static_cast<size_t>(old.feature_count());
  for (size_t c = 0; c < old.channels.size(); ++c) {
    const TorqueChannel& from = old.channels[c];
    TorqueChannel& to = m.channels[c];
    std::vector<std::pair<uint32_t, size_t>> order;  // (new position, index in the old list)
    order.reserve(from.triangles.size());
    for (size_t i = 0; i < from.triangles.size(); ++i) order.emplace_back(new_position[from.triangles[i]], i);
    std::sort(order.begin(), order.end());
    for (size_t j = 0; j < order.size(); ++j) {
      to.triangles[j] = order[j].first;
      std::copy_n(from.predictor_delta.begin() + static_cast<std::ptrdiff_t>(block * order[j].second), block,
                  to.predictor_delta.begin() + static_cast<std::ptrdiff_t>(block * j));
    }
  }
}

}  // namespace

TorqueModel carry_over_model(const TorqueModel& old, const SurfaceCorrespondence& s) {
  const size_t W = old.welded_count();
  const int F = old.feature_count();
  TorqueModel m = old;
  m.gltf_vertex_count = static_cast<uint32_t>(s.weld_map.size());
  m.weld_map = s.weld_map;
  m.representative = s.representative;
  m.triangles = s.triangles;
  // The rest shape as the asset stores it (float32); everything below is computed from the rounded one.
  std::vector<Vec3> rest(W);
  for (size_t w = 0; w < W; ++w)
    for (int c = 0; c < 3; ++c) {
      m.rest_positions[3 * w + c] = to_float(s.rest[w][c]);
      rest[w][c] = m.rest_positions[3 * w + c];
    }
  std::vector<uint8_t> anchor(W, 1);
  for (uint32_t f : old.free_vertices) anchor[f] = 0;
  const PoissonSystem sys = build_poisson_system(m.triangles, rest, anchor);
  if (sys.free_vertices != old.free_vertices || sys.active_triangles.size() != old.active_triangles.size())
    throw Error("the rewritten mesh's triangles give another free region than the model's (" + std::to_string(sys.active_triangles.size()) +
                " active triangles, the model has " + std::to_string(old.active_triangles.size()) + ")");
  store_poisson_system(sys, m);  // the free vertices are the model's own (checked above)
  const size_t A = sys.active_triangles.size();
  m.rest_frame_inverse.assign(9 * A, 0.f);
  const size_t block = 9 * static_cast<size_t>(F);
  const bool paper = !old.triangle_frame.empty();
  std::vector<uint32_t> new_position(A);  // per old active-triangle position: its new one
  for (size_t k = 0; k < A; ++k) {
    const uint32_t t = sys.active_triangles[k];
    const uint32_t t_old = s.model_triangle[t];
    const auto it = std::lower_bound(old.active_triangles.begin(), old.active_triangles.end(), t_old);
    if (it == old.active_triangles.end() || *it != t_old)
      throw Error("triangle " + std::to_string(t) + " is active in the rewritten mesh but its model triangle " + std::to_string(t_old) +
                  " is not");
    const size_t k_old = static_cast<size_t>(it - old.active_triangles.begin());
    new_position[k_old] = static_cast<uint32_t>(k);
    const Triangle& tri = m.triangles[t];
    const Mat3 vinv = triangle_frame(rest[tri[0]], rest[tri[1]], rest[tri[2]]).inverse();
    for (int col = 0; col < 3; ++col)
      for (int r = 0; r < 3; ++r) m.rest_frame_inverse[9 * k + 3 * col + r] = to_float(vinv(r, col));
    std::copy_n(old.predictor_min.begin() + static_cast<std::ptrdiff_t>(block * k_old), block,
                m.predictor_min.begin() + static_cast<std::ptrdiff_t>(block * k));
    if (!old.predictor_max.empty())  // layout version 2 has no maximum set (its channels' deltas instead)
      std::copy_n(old.predictor_max.begin() + static_cast<std::ptrdiff_t>(block * k_old), block,
                  m.predictor_max.begin() + static_cast<std::ptrdiff_t>(block * k));
    if (paper) m.triangle_frame[k] = old.triangle_frame[k_old];
  }
  carry_over_channels(old, new_position, m);
  return m;
}

}  // namespace tsk
