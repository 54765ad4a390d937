#include "runtime/normal_correction.h"

#include <algorithm>
#include <cmath>

#include "runtime/packed_row.h"
#include "runtime/triangle_kernel.h"

namespace tsk {

namespace {
constexpr int L = NormalCorrection::kLanes;
size_t whole_lanes(size_t n) { return (n + L - 1) / L * L; }
}  // namespace

NormalCorrection::NormalCorrection(const TorqueModel& m, const std::vector<uint32_t>& copy_offset, const std::vector<uint32_t>& copy_vertex)
    : model_(m) {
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
  for (uint32_t t : m.active_triangles)
    for (uint32_t c : m.triangles[t]) active_slot_.push_back(near_slot_[c]);
  for (uint32_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& tri = m.triangles[t];
    const uint8_t near = static_cast<uint8_t>(is_near[tri[0]] | is_near[tri[1]] << 1 | is_near[tri[2]] << 2);
    if (!near || active_index[t] >= 0) continue;
    border_triangle_.push_back(t);
    border_near_.push_back(near);
  }
  for (size_t i = 0; i < near_vertex_.size(); ++i)
    for (uint32_t e = copy_offset[near_vertex_[i]]; e < copy_offset[near_vertex_[i] + 1]; ++e) {
      copy_vertex_.push_back(copy_vertex[e]);
      copy_near_.push_back(static_cast<uint32_t>(i));
    }
  copies_ = copy_vertex_.size();
  // Padding lanes repeat the first copy: computed, never written back.
  copy_vertex_.resize(whole_lanes(copies_), copies_ ? copy_vertex_[0] : 0);
  copy_near_.resize(whole_lanes(copies_), 0);
  sums_.assign(8 * near_vertex_.size(), 0.f);
}

void NormalCorrection::run(const Vec3* y, const Vec3* y_lbs, const float* lbs_face, float* normals) {
  const size_t nn = near_vertex_.size();
  if (!nn) return;
  std::fill(sums_.begin(), sums_.end(), 0.f);
  // 1. Face normals (y1 − y0) × (y2 − y0), differenced in double, into the near corners' sums: the
  // active triangles (all three corners near; their LBS faces differ) in one tight loop, then the
  // border triangles without a free corner (the same face on both sides).
  auto face = [](const Vec3* p, const Triangle& t) {
    const Vec3 f = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    return PackedRow{static_cast<float>(f[0]), static_cast<float>(f[1]), static_cast<float>(f[2]), 0.f};
  };
  auto add = [&](uint32_t slot, PackedRow final_face, PackedRow lbs_face_row) {
    float* acc = &sums_[8 * static_cast<size_t>(slot)];
    store_row(acc, load_row(acc) + final_face);
    store_row(acc + 4, load_row(acc + 4) + lbs_face_row);
  };
  const size_t na = model_.active_triangles.size();
  constexpr size_t F = TriangleKernel::kLanes;  // lbs_face is lane-major: [k / F][3][k % F]
  for (size_t k0 = 0; k0 < na; k0 += F) {
    const float* block = lbs_face ? lbs_face + 3 * k0 : nullptr;
    for (size_t l = 0; l < F && k0 + l < na; ++l) {
      const size_t k = k0 + l;
      const Triangle& t = model_.triangles[model_.active_triangles[k]];
      const PackedRow rf = face(y, t);
      const PackedRow rl = block ? PackedRow{block[l], block[F + l], block[2 * F + l], 0.f} : face(y_lbs, t);
      for (int c = 0; c < 3; ++c) add(active_slot_[3 * k + c], rf, rl);
    }
  }
  for (size_t i = 0; i < border_triangle_.size(); ++i) {
    const Triangle& t = model_.triangles[border_triangle_[i]];
    const PackedRow rf = face(y, t);
    for (int c = 0; c < 3; ++c)
      if (border_near_[i] >> c & 1) add(near_slot_[t[c]], rf, rf);
  }
  // 2. Per glTF copy of a near vertex, eight lanes at a time: the smallest rotation taking A to B as
  // the unnormalised quaternion q = (|A||B| + A·B, A × B), and n = s·m + 2(q·m) q + 2 q_w (q × m) with
  // s = q_w² − |q|², renormalised (rotating by an unnormalised quaternion scales by its squared
  // norm). Where the spec keeps m_v (a zero sum, or A and B opposite) q becomes the identity, so the
  // lane loop has no branch.
  for (size_t b = 0; b < copies_; b += L) {
    alignas(32) float m[3][L], A[3][L], B[3][L], out[3][L];
    for (int l = 0; l < L; ++l) {
      const float* n = normals + 3 * static_cast<size_t>(copy_vertex_[b + l]);
      const float* S = &sums_[8 * static_cast<size_t>(copy_near_[b + l])];
      for (int c = 0; c < 3; ++c) {
        m[c][l] = n[c];
        B[c][l] = S[c];
        A[c][l] = S[4 + c];
      }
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
      const float inv = 1.f / std::sqrt(nx * nx + ny * ny + nz * nz);
      out[0][l] = nx * inv;
      out[1][l] = ny * inv;
      out[2][l] = nz * inv;
    }
    for (int l = 0; l < L && b + l < copies_; ++l) {
      float* n = normals + 3 * static_cast<size_t>(copy_vertex_[b + l]);
      for (int c = 0; c < 3; ++c) n[c] = out[c][l];
    }
  }
}

}  // namespace tsk
