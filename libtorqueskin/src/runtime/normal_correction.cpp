#include "runtime/normal_correction.h"

#include <algorithm>
#include <cmath>

#include "runtime/packed_row.h"
#include "runtime/triangle_kernel.h"
#include "util/group_by_key.h"

namespace tsk {

namespace {
constexpr int L = NormalCorrection::kLanes;
size_t whole_lanes(size_t n) { return (n + L - 1) / L * L; }
}  // namespace

NormalCorrection::NormalCorrection(const TorqueModel& m, const std::vector<uint32_t>& copy_offset, const std::vector<uint32_t>& copy_vertex,
                                   size_t active_slots)
    : model_(m), active_slots_(std::max(active_slots, m.active_triangles.size())) {
  const size_t nw = m.welded_count();
  std::vector<uint8_t> is_near(nw, 0);
  std::vector<int32_t> active_index(m.triangles.size(), -1);
  for (size_t k = 0; k < m.active_triangles.size(); ++k) {
    active_index[m.active_triangles[k]] = static_cast<int32_t>(k);
    for (uint32_t c : m.triangles[m.active_triangles[k]]) is_near[c] = 1;
  }
  near_slot_.assign(nw, 0);
  for (uint32_t w = 0; w < nw; ++w)
    if (is_near[w]) {
      near_slot_[w] = static_cast<uint32_t>(near_vertex_.size());
      near_vertex_.push_back(w);
    }
  for (uint32_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& tri = m.triangles[t];
    if ((is_near[tri[0]] | is_near[tri[1]] | is_near[tri[2]]) && active_index[t] < 0) border_triangle_.push_back(t);
  }
  // Face slots: the active triangles at k, then the border ones after active_slots_.
  std::vector<std::pair<uint32_t, uint32_t>> faces;  // (triangle, slot)
  for (size_t k = 0; k < m.active_triangles.size(); ++k) faces.emplace_back(m.active_triangles[k], static_cast<uint32_t>(k));
  for (size_t i = 0; i < border_triangle_.size(); ++i) faces.emplace_back(border_triangle_[i], static_cast<uint32_t>(active_slots_ + i));
  for (const auto& f : faces)
    for (uint32_t c : m.triangles[f.first]) face_corner_.push_back(c);
  // Each near vertex's ring: the faces with it as a corner, ascending (the spec's sum, in face order).
  std::vector<uint32_t> ring_slot, ring_face;
  for (const auto& f : faces)
    for (uint32_t c : m.triangles[f.first])
      if (is_near[c]) {
        ring_slot.push_back(near_slot_[c]);
        ring_face.push_back(f.second);
      }
  group_by_key(ring_slot, near_vertex_.size(), ring_offset_, ring_face_);
  for (uint32_t& e : ring_face_) e = ring_face[e];
  for (size_t i = 0; i < near_vertex_.size(); ++i)
    for (uint32_t e = copy_offset[near_vertex_[i]]; e < copy_offset[near_vertex_[i] + 1]; ++e) {
      copy_vertex_.push_back(copy_vertex[e]);
      copy_near_.push_back(static_cast<uint32_t>(i));
    }
  copies_ = copy_vertex_.size();
  // Padding lanes repeat the first copy: computed, never written back.
  copy_vertex_.resize(whole_lanes(copies_), copies_ ? copy_vertex_[0] : 0);
  copy_near_.resize(whole_lanes(copies_), 0);
  faces_.assign(kFaceStride * (active_slots_ + border_triangle_.size()), 0.f);
  sums_.assign(8 * near_vertex_.size(), 0.f);
}

// On x86-64 also compiled for AVX2 (one instruction per eight lanes), picked at load time; no FMA
// contraction in either, so both give the same bits (as the triangle kernel).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void NormalCorrection::run(const float* y, const float* y_lbs, bool lbs_faces_given, float* normals) {
  const size_t nn = near_vertex_.size();
  if (!nn) return;
  // 1. Face normals (y1 − y0) × (y2 − y0), final and LBS, into the face slots: the active triangles
  // (the kernel's LBS faces, already in their slots, or from y_lbs), then the border triangles
  // without a free corner (the same face both ways).
  auto face = [](const float* p, const uint32_t* corner) {
    const PackedRow p0 = load_row(p + 4 * static_cast<size_t>(corner[0]));
    return cross_rows(load_row(p + 4 * static_cast<size_t>(corner[1])) - p0, load_row(p + 4 * static_cast<size_t>(corner[2])) - p0);
  };
  const size_t na = model_.active_triangles.size(), nb = border_triangle_.size();
  const uint32_t* corner = face_corner_.data();  // locals: the stores below could alias the members
  float* faces = faces_.data();
  for (size_t k = 0; k < na; ++k) store_row(faces + kFaceStride * k, face(y, corner + 3 * k));
  if (!lbs_faces_given)
    for (size_t k = 0; k < na; ++k) store_row(faces + kFaceStride * k + 4, face(y_lbs, corner + 3 * k));
  float* border = faces + kFaceStride * active_slots_;
  for (size_t i = 0; i < nb; ++i) {
    const PackedRow f = face(y, corner + 3 * (na + i));
    store_row(border + kFaceStride * i, f);
    store_row(border + kFaceStride * i + 4, f);
  }
  // Each near vertex's sums B (final) and A (LBS) over its ring, gathered in registers.
  const uint32_t *ring_offset = ring_offset_.data(), *ring_face = ring_face_.data();
  float* sums = sums_.data();
  for (size_t i = 0; i < nn; ++i) {
    PackedRow b = {0.f, 0.f, 0.f, 0.f}, a = b;
    for (uint32_t e = ring_offset[i]; e < ring_offset[i + 1]; ++e) {
      const float* f = faces + kFaceStride * static_cast<size_t>(ring_face[e]);
      b += load_row(f);
      a += load_row(f + 4);
    }
    float* sum = sums + 8 * i;
    store_row(sum, b);
    store_row(sum + 4, a);
  }
  // 2. Per glTF copy of a near vertex, eight lanes at a time: the smallest rotation taking A to B as
  // the unnormalised quaternion q = (|A||B| + A·B, A × B), and n = s·m + 2(q·m) q + 2 q_w (q × m) with
  // s = q_w² − |q|², renormalised (rotating by an unnormalised quaternion scales by its squared
  // norm). Where the spec keeps m_v (a zero sum, or A and B opposite) q becomes the identity, so the
  // lane loop has no branch.
  for (size_t b = 0; b < copies_; b += L) {
    // Each lane's m, B and A as rows, four lanes at a time to lanes in registers, then stored whole.
    alignas(32) float m[3][L], A[3][L], B[3][L], out[3][L];
    static_assert(L == 8, "two rows of four lanes make one vector of L lanes");
    PackedRow mv[3][2], av[3][2], bv[3][2];
    for (int h = 0; h < 2; ++h) {
      PackedRow mr[4], ar[4], br[4];
      for (int j = 0; j < 4; ++j) {
        const float* n = normals + 3 * static_cast<size_t>(copy_vertex_[b + 4 * h + j]);
        const float* S = &sums_[8 * static_cast<size_t>(copy_near_[b + 4 * h + j])];
        mr[j] = PackedRow{n[0], n[1], n[2], 0.f};
        br[j] = load_row(S);
        ar[j] = load_row(S + 4);
      }
      rows_to_lanes(mr, mv[0][h], mv[1][h], mv[2][h]);
      rows_to_lanes(br, bv[0][h], bv[1][h], bv[2][h]);
      rows_to_lanes(ar, av[0][h], av[1][h], av[2][h]);
    }
    for (int c = 0; c < 3; ++c) {
      store_eight(m[c], mv[c][0], mv[c][1]);
      store_eight(B[c], bv[c][0], bv[c][1]);
      store_eight(A[c], av[c][0], av[c][1]);
    }
    for (int l = 0; l < L; ++l) {
      const float bx = B[0][l], by = B[1][l], bz = B[2][l], ax = A[0][l], ay = A[1][l], az = A[2][l];
      const float a2 = ax * ax + ay * ay + az * az, b2 = bx * bx + by * by + bz * bz;
      const float ab = std::sqrt(a2 * b2);
      const float w = ab + ax * bx + ay * by + az * bz;
      const float keep = static_cast<float>((a2 > 0.f) & (b2 > 0.f) & (w > 1e-6f * ab));  // 1: rotate
      const float qx = keep * (ay * bz - az * by), qy = keep * (az * bx - ax * bz), qz = keep * (ax * by - ay * bx);
      const float qw = keep * w + (1.f - keep);
      const float scale = qw * qw - (qx * qx + qy * qy + qz * qz);
      const float mx = m[0][l], my = m[1][l], mz = m[2][l];
      const float d = 2.f * (qx * mx + qy * my + qz * mz), h = 2.f * qw;
      const float nx = scale * mx + d * qx + h * (qy * mz - qz * my);
      const float ny = scale * my + d * qy + h * (qz * mx - qx * mz);
      const float nz = scale * mz + d * qz + h * (qx * my - qy * mx);
      // m arrives unnormalised (skin_stream.h); a zero one gives the spec's (0, 0, 1).
      const float len2 = nx * nx + ny * ny + nz * nz, zero = static_cast<float>(len2 <= 0.f);
      const float inv = 1.f / std::sqrt(len2 + zero);
      out[0][l] = nx * inv;
      out[1][l] = ny * inv;
      out[2][l] = nz * inv + zero;
    }
    for (int l = 0; l < L && b + l < copies_; ++l) {
      float* n = normals + 3 * static_cast<size_t>(copy_vertex_[b + l]);
      for (int c = 0; c < 3; ++c) n[c] = out[c][l];
    }
  }
}

}  // namespace tsk
