#include "runtime/triangle_kernel.h"

#include <algorithm>
#include <cmath>

#include "model/deformation_gradient.h"
#include "model/linear_gradient.h"
#include "model/rotation.h"
#include "runtime/packed_row.h"
#include "runtime/rotation_blend.h"

namespace tsk {

namespace {

constexpr int L = TriangleKernel::kLanes;

// float32-accurate series (remainders below 3e-9) on the ranges run() accepts: rotation vectors up
// to 1 rad, minimum/maximum quaternions up to 0.39 rad apart, blend weights f_r in [-1, 2].
inline float sinc5(float x2) {  // sin(x)/x, x² <= 0.64
  return 1.f + x2 * (-1.f / 6 + x2 * (1.f / 120 + x2 * (-1.f / 5040 + x2 * (1.f / 362880))));
}
inline float cos5(float x2) {  // cos(x), x² <= 0.25
  return 1.f + x2 * (-0.5f + x2 * (1.f / 24 + x2 * (-1.f / 720 + x2 * (1.f / 40320))));
}
inline float atanc6(float r2) {  // atan(r)/r, r² <= 0.04
  return 1.f + r2 * (-1.f / 3 + r2 * (1.f / 5 + r2 * (-1.f / 7 + r2 * (1.f / 9 + r2 * (-1.f / 11)))));
}

}  // namespace

TriangleKernel::TriangleKernel(const TorqueModel& m, const PredictorBasis& min, const PredictorBasis& max, const std::vector<Vec3>& rest,
                               const std::vector<int32_t>& rhs_row)
    : count_(m.active_triangles.size()),
      blocks_((count_ + L - 1) / L),
      rank_min_(min.rank),
      rank_max_(max.rank),
      base_(m.formulation == Formulation::LbsRelative ? Base::LbsGradient
            : m.formulation == Formulation::Paper     ? Base::FrameRotation
                                                      : Base::Identity),
      linear_(m.formulation == Formulation::RestLinear) {
  const bool lbs_relative = base_ == Base::LbsGradient;
  const int RT = rank_min_ + rank_max_;
  coef_.assign(blocks_ * RT * 9 * L, 0.f);
  vinv_.assign(blocks_ * 9 * L, 0.f);
  edge_.assign(blocks_ * 6 * L, 0.f);
  corner_.assign(blocks_ * 3 * L, 0);
  // Anchor corners and padding lanes add into one scratch row after the real ones: a branch on
  // "is this corner free" would mispredict on every irregular border.
  int32_t last_row = -1;
  for (int32_t r : rhs_row) last_row = std::max(last_row, r);
  rhs_rows_ = static_cast<size_t>(last_row + 1) + 1;
  const int32_t scratch = static_cast<int32_t>(rhs_rows_ - 1);
  rhs_row_.assign(blocks_ * 3 * L, scratch);
  frame_.assign(blocks_ * L, 0);
  for (size_t b = 0; b < blocks_; ++b)
    for (int l = 0; l < L; ++l) {
      const size_t k = b * L + l < count_ ? b * L + l : b * L;
      for (int e = 0; e < RT; ++e)
        for (int r = 0; r < 9; ++r) {
          const double c =
              e < rank_min_ ? min.coefficients[(k * rank_min_ + e) * 9 + r] : max.coefficients[(k * rank_max_ + e - rank_min_) * 9 + r];
          coef_[((b * RT + e) * 9 + r) * L + l] = static_cast<float>(c);
        }
      for (int i = 0; i < 9; ++i)  // the paper and rest bases are the frame itself or I: V̂⁻¹ = I there
        vinv_[(b * 9 + i) * L + l] = lbs_relative ? m.rest_frame_inverse[9 * k + i] : (i % 4 == 0 ? 1.f : 0.f);
      const Triangle& t = m.triangles[m.active_triangles[k]];
      for (int c = 0; c < 3; ++c) {
        corner_[(b * 3 + c) * L + l] = t[c];
        if (b * L + l < count_ && rhs_row[t[c]] >= 0) rhs_row_[(b * 3 + c) * L + l] = rhs_row[t[c]];
        const Vec3 e = m.area[k] * (2.0 * rest[t[c]] - rest[t[(c + 1) % 3]] - rest[t[(c + 2) % 3]]);
        if (c < 2)  // corner 2's is minus the sum of the other two
          for (int i = 0; i < 3; ++i) edge_[(b * 6 + 3 * c + i) * L + l] = static_cast<float>(e[i]);
      }
      if (base_ == Base::FrameRotation) frame_[b * L + l] = m.triangle_frame[k];
    }
}

void TriangleKernel::predict(size_t k, const double* zmin, const double* zmax, double* ymin, double* ymax) const {
  const int RT = rank_min_ + rank_max_;
  const size_t b = k / L, l = k % L;
  for (int r = 0; r < 9; ++r) {
    double a = 0.0, c = 0.0;
    for (int e = 0; e < rank_min_; ++e) a += static_cast<double>(coef_[((b * RT + e) * 9 + r) * L + l]) * zmin[e];
    for (int e = 0; e < rank_max_; ++e) c += static_cast<double>(coef_[((b * RT + rank_min_ + e) * 9 + r) * L + l]) * zmax[e];
    ymin[r] = a;
    ymax[r] = c;
  }
}

void TriangleKernel::reference(size_t k, const double* zmin, const double* zmax, double fr, double fs, const float* y, const Mat3* frames,
                               Vec3* contribution) const {  // contribution: this triangle's 3
  const size_t b = k / L, l = k % L;
  double ymin[9], ymax[9];
  predict(k, zmin, zmax, ymin, ymax);
  Vec6 sv;
  for (int r = 0; r < 6; ++r) sv[r] = (1.0 - fs) * ymin[3 + r] + fs * ymax[3 + r];
  if (linear_) {
    Vec3 rv;
    for (int r = 0; r < 3; ++r) rv[r] = (1.0 - fr) * ymin[r] + fr * ymax[r];
    const Mat3 D = linear_compose(rv, sv);
    for (int c = 0; c < 3; ++c) {
      Vec3 e;
      for (int i = 0; i < 3; ++i)
        e[i] = c < 2 ? edge_[(b * 6 + 3 * c + i) * L + l] : -(edge_[(b * 6 + i) * L + l] + edge_[(b * 6 + 3 + i) * L + l]);
      contribution[c] = D * e;
    }
    return;
  }
  const Mat3 R = blend_rotation(ymin, ymax, fr);
  Mat3 base = Mat3::Identity();  // the rest formulation's
  if (base_ == Base::LbsGradient) {
    Mat3 vinv;
    for (int i = 0; i < 9; ++i) vinv(i % 3, i / 3) = vinv_[(b * 9 + i) * L + l];
    auto at = [&](int c) {
      const float* p = y + 4 * static_cast<size_t>(corner_[(b * 3 + c) * L + l]);
      return Vec3(p[0], p[1], p[2]);
    };
    base = deformation_gradient(vinv, at(0), at(1), at(2));
  } else if (base_ == Base::FrameRotation) {
    base = frames[frame_[b * L + l]];
  }
  const Mat3 D = base * R * unpack_symmetric(sv);
  for (int c = 0; c < 3; ++c) {
    Vec3 e;
    for (int i = 0; i < 3; ++i)
      e[i] = c < 2 ? edge_[(b * 6 + 3 * c + i) * L + l] : -(edge_[(b * 6 + i) * L + l] + edge_[(b * 6 + 3 + i) * L + l]);
    contribution[c] = D * e;
  }
}

// On x86-64 the loop is also compiled for AVX2 (8 lanes per instruction instead of 4) and picked at
// load time; the lanes' arithmetic is the same in both (no FMA contraction), so are the results.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void TriangleKernel::run(const double* zmin, const double* zmax, double fr_d, double fs_d, const float* y, const Mat3* frames,
                         float* rhs, float* lbs_face_normal, size_t lbs_face_stride) const {
  const int RT = rank_min_ + rank_max_;
  const float fr = static_cast<float>(fr_d), fs = static_cast<float>(fs_d);
  for (size_t b = 0; b < blocks_; ++b) {
    // Predictors: every lane's 18 outputs from the set's coordinates z.
    alignas(32) float p[18][L];
    const float* C = &coef_[b * RT * 9 * L];
    for (int set = 0; set < 2; ++set) {
      const int first = set ? rank_min_ : 0, end = set ? RT : rank_min_;
      const double* z = set ? zmax - rank_min_ : zmin;
      float* out = p[9 * set];
      if (first == end) {
        for (int i = 0; i < 9 * L; ++i) out[i] = 0.f;
        continue;
      }
      // The rotation rows (0-2) take z (rest-linear: z times 1 - f_r or f_r, so r comes out as the sum
      // of the two sets' rows); the scale/shear rows (3-8) take z times the set's blend weight
      // (1 - f_s or f_s), so S comes out as the sum of the two sets' rows.
      const float w = set ? fs : 1.f - fs;
      const float wr = linear_ ? (set ? fr : 1.f - fr) : 1.f;  // × 1 is exact: the others are unchanged
      const float z0 = static_cast<float>(z[first]), z0w = z0 * w, z0r = z0 * wr;
      for (int i = 0; i < 3 * L; ++i) out[i] = C[first * 9 * L + i] * z0r;  // the first term assigns
      for (int i = 3 * L; i < 9 * L; ++i) out[i] = C[first * 9 * L + i] * z0w;
      for (int e = first + 1; e < end; ++e) {
        const float ze = static_cast<float>(z[e]), zew = ze * w, zer = ze * wr;
        for (int i = 0; i < 3 * L; ++i) out[i] += C[e * 9 * L + i] * zer;
        for (int i = 3 * L; i < 9 * L; ++i) out[i] += C[e * 9 * L + i] * zew;
      }
    }
    // The base gradient as P · Q per lane: P = V, Q = V̂⁻¹ (default), P = the frame, Q = I (paper), or
    // P = Q = I (rest).
    alignas(32) float B[9][L];   // P, row-major
    alignas(32) float fn[3][L];  // the LBS face normals (cross of the edges), for the normals step
    if (base_ == Base::LbsGradient) {
      alignas(32) float e1[3][L], e2[3][L];
      const uint32_t* corner = &corner_[b * 3 * L];
      // The corners' rows, four lanes at a time to lanes in registers, stored as whole vectors of
      // L lanes (the lane loop below loads them whole; see store_eight).
      static_assert(L == 8, "two rows of four lanes make one vector of L lanes");
      PackedRow v1[3][2], v2[3][2];
      for (int h = 0; h < 2; ++h) {
        PackedRow d1[4], d2[4];
        for (int j = 0; j < 4; ++j) {
          const PackedRow y0 = load_row(y + 4 * static_cast<size_t>(corner[4 * h + j]));
          d1[j] = load_row(y + 4 * static_cast<size_t>(corner[L + 4 * h + j])) - y0;
          d2[j] = load_row(y + 4 * static_cast<size_t>(corner[2 * L + 4 * h + j])) - y0;
        }
        rows_to_lanes(d1, v1[0][h], v1[1][h], v1[2][h]);
        rows_to_lanes(d2, v2[0][h], v2[1][h], v2[2][h]);
      }
      for (int i = 0; i < 3; ++i) {
        store_eight(e1[i], v1[i][0], v1[i][1]);
        store_eight(e2[i], v2[i][0], v2[i][1]);
      }
      for (int l = 0; l < L; ++l) {
        // V = [e1, e2, n/√|n|] (deformation_gradient.h); base = V · V̂⁻¹, applied as V · (V̂⁻¹ · v).
        const float n0 = e1[1][l] * e2[2][l] - e1[2][l] * e2[1][l];
        const float n1 = e1[2][l] * e2[0][l] - e1[0][l] * e2[2][l];
        const float n2 = e1[0][l] * e2[1][l] - e1[1][l] * e2[0][l];
        fn[0][l] = n0;
        fn[1][l] = n1;
        fn[2][l] = n2;
        const float len2 = n0 * n0 + n1 * n1 + n2 * n2;
        // 1/√|n| without a branch or select (either stops the loop vectorising): a degenerate triangle
        // has n = 0 anyway, and 1e-30 is below float resolution of any real |n|².
        const float s = 1.f / std::sqrt(std::sqrt(len2 + 1e-30f));
        const float n[3] = {n0 * s, n1 * s, n2 * s};
        for (int r = 0; r < 3; ++r) {
          B[3 * r][l] = e1[r][l];
          B[3 * r + 1][l] = e2[r][l];
          B[3 * r + 2][l] = n[r];
        }
      }
    } else if (base_ == Base::FrameRotation) {
      for (int l = 0; l < L; ++l) {
        const Mat3& F = frames[frame_[b * L + l]];
        for (int i = 0; i < 9; ++i) B[i][l] = static_cast<float>(F(i / 3, i % 3));
      }
    } else if (!linear_) {  // rest: the identity (rest-linear reads no base)
      for (int i = 0; i < 9; ++i)
        for (int l = 0; l < L; ++l) B[i][l] = i % 4 == 0 ? 1.f : 0.f;
    }
    // Blend, compose, and the right-hand-side shares.
    alignas(32) float out[9][L];
    alignas(32) int ok[L];
    const float* ed = &edge_[b * 6 * L];
    const float* vi = &vinv_[b * 9 * L];
    if (linear_) {
      // D·e = S·e + r × e (the base and V̂⁻¹ are I in rest space); every lane is exact, none falls back.
      for (int l = 0; l < L; ++l) {
        const float rx = p[0][l] + p[9][l], ry = p[1][l] + p[10][l], rz = p[2][l] + p[11][l];
        float sv[6];
        for (int i = 0; i < 6; ++i) sv[i] = p[3 + i][l] + p[12 + i][l];
        for (int c = 0; c < 2; ++c) {
          const float e0 = ed[(3 * c) * L + l], e1 = ed[(3 * c + 1) * L + l], e2 = ed[(3 * c + 2) * L + l];
          out[3 * c][l] = sv[0] * e0 + sv[3] * e1 + sv[4] * e2 + (ry * e2 - rz * e1);
          out[3 * c + 1][l] = sv[3] * e0 + sv[1] * e1 + sv[5] * e2 + (rz * e0 - rx * e2);
          out[3 * c + 2][l] = sv[4] * e0 + sv[5] * e1 + sv[2] * e2 + (rx * e1 - ry * e0);
        }
        for (int r = 0; r < 3; ++r) out[6 + r][l] = -(out[r][l] + out[3 + r][l]);
        ok[l] = 1;
      }
    }
    if (!linear_)
      for (int l = 0; l < L; ++l) {
        const float ax = p[0][l], ay = p[1][l], az = p[2][l], bx = p[9][l], by = p[10][l], bz = p[11][l];
        const float a2 = ax * ax + ay * ay + az * az, b2 = bx * bx + by * by + bz * bz;
        const float sa = 0.5f * sinc5(0.25f * a2), sb = 0.5f * sinc5(0.25f * b2);
        const float qa[4] = {sa * ax, sa * ay, sa * az, cos5(0.25f * a2)};
        float qb[4] = {sb * bx, sb * by, sb * bz, cos5(0.25f * b2)};
        const float dot = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
        const float sign = dot < 0.f ? -1.f : 1.f;  // the shorter arc
        float d2 = 0.f, s2 = 0.f;
        for (int i = 0; i < 4; ++i) {
          qb[i] *= sign;
          d2 += (qa[i] - qb[i]) * (qa[i] - qb[i]);
          s2 += (qa[i] + qb[i]) * (qa[i] + qb[i]);
        }
        // φ = 2·atan(|qa − qb| / |qa + qb|); only φ² is needed, and sin(uφ)/sin φ ∝ u·sinc(uφ) up to
        // the common 1/sinc φ, which the normalisation below removes.
        const float r2 = d2 / s2;
        const float at = atanc6(r2);
        const float phi2 = 4.f * r2 * at * at;
        const float u = 1.f - fr;
        const float up2 = u * u * phi2, tp2 = fr * fr * phi2;
        const float wa = u * sinc5(up2), wb = fr * sinc5(tp2);
        const float qx = wa * qa[0] + wb * qb[0], qy = wa * qa[1] + wb * qb[1], qz = wa * qa[2] + wb * qb[2], qw = wa * qa[3] + wb * qb[3];
        const float k2 = 2.f / (qx * qx + qy * qy + qz * qz + qw * qw);
        const float R[3][3] = {{1.f - k2 * (qy * qy + qz * qz), k2 * (qx * qy - qz * qw), k2 * (qx * qz + qy * qw)},
                               {k2 * (qx * qy + qz * qw), 1.f - k2 * (qx * qx + qz * qz), k2 * (qy * qz - qx * qw)},
                               {k2 * (qx * qz - qy * qw), k2 * (qy * qz + qx * qw), 1.f - k2 * (qx * qx + qy * qy)}};
        ok[l] = (a2 <= 1.f) & (b2 <= 1.f) & (r2 <= 0.04f) & (up2 <= 0.64f) & (tp2 <= 0.64f);
        float sv[6];
        for (int i = 0; i < 6; ++i) sv[i] = p[3 + i][l] + p[12 + i][l];
        const float S[3][3] = {{sv[0], sv[3], sv[4]}, {sv[3], sv[1], sv[5]}, {sv[4], sv[5], sv[2]}};
        // D·e = P·(Q·(R·(S·e))) for corners 0 and 1: four mat-vecs each instead of 3×3 products.
        // The corners' edges sum to zero (Σ_c 2x̂_c − x̂_o1 − x̂_o2 = 0), so corner 2's share is minus
        // the other two.
        for (int c = 0; c < 2; ++c) {
          const float e0 = ed[(3 * c) * L + l], e1 = ed[(3 * c + 1) * L + l], e2 = ed[(3 * c + 2) * L + l];
          float u[3], v[3], w[3];
          for (int r = 0; r < 3; ++r) u[r] = S[r][0] * e0 + S[r][1] * e1 + S[r][2] * e2;
          for (int r = 0; r < 3; ++r) v[r] = R[r][0] * u[0] + R[r][1] * u[1] + R[r][2] * u[2];
          for (int r = 0; r < 3; ++r)
            w[r] = vi[r * L + l] * v[0] + vi[(3 + r) * L + l] * v[1] + vi[(6 + r) * L + l] * v[2];  // column-major
          for (int r = 0; r < 3; ++r) out[3 * c + r][l] = B[3 * r][l] * w[0] + B[3 * r + 1][l] * w[1] + B[3 * r + 2][l] * w[2];
        }
        for (int r = 0; r < 3; ++r) out[6 + r][l] = -(out[r][l] + out[3 + r][l]);
      }
    if (base_ == Base::LbsGradient)
      for (int h = 0; h < L; h += 4)
        lanes_to_rows(&fn[0][h], &fn[1][h], &fn[2][h], lbs_face_normal + lbs_face_stride * (b * L + h), lbs_face_stride);
    // The shares as packed rows per lane.
    alignas(16) float share[3][L][4];
    for (int c = 0; c < 3; ++c)
      for (int h = 0; h < L; h += 4) lanes_to_rows(&out[3 * c][h], &out[3 * c + 1][h], &out[3 * c + 2][h], share[c][h]);
    // Each corner's share goes straight into its right-hand-side row (ascending k per row; anchors
    // and padding into the scratch row).
    for (int l = 0; l < L; ++l) {
      const size_t k = b * L + l;
      if (!ok[l] && k < count_) {
        Vec3 ref[3];
        reference(k, zmin, zmax, fr_d, fs_d, y, frames, ref);
        for (int c = 0; c < 3; ++c) {
          for (int i = 0; i < 3; ++i) share[c][l][i] = static_cast<float>(ref[c][i]);
          share[c][l][3] = 0.f;
        }
      }
      for (int c = 0; c < 3; ++c) {
        float* dst = rhs + 4 * static_cast<size_t>(rhs_row_[(b * 3 + c) * L + l]);
        store_row(dst, load_row(dst) + load_row(share[c][l]));
      }
    }
  }
}

}  // namespace tsk
