// The per-triangle step of a frame (the paper Fig. 3, "predict, blend, compose"), eight active
// triangles at a time in float32 lanes so the compiler vectorises it:
//   y_min, y_max = C_k z_min, C_k z_max          (predictors in their shared bases, predictor_basis.h)
//   R = slerp(exp(y_min[0:3]), exp(y_max[0:3]), f_r),   S = (1 − f_s) S_min + f_s S_max
//   D = base · R · S,   base = D_lbs (default), the frame node's rotation (paper formulation) or the
//                       identity (rest formulation: the gradient of the un-skinned shape itself)
//   b[row of corner c] += D · edge[3k + c]        (its share of the Poisson right-hand side, poisson.h;
//                                                 corner 2's is −(corner 0's + corner 1's): Σ edges = 0)
// exp and slerp use short Taylor series (float32-accurate) where the angles are small, which is where
// run time spends almost all of its triangles; a lane outside that range is recomputed in double
// with the reference quat_exp / slerp_shortest. float32 is what the stored predictors, the positions
// and the GPU runtime carry.
#pragma once
#include <torqueskin/model.h>

#include <vector>

#include "runtime/predictor_basis.h"

namespace tsk {

class TriangleKernel {
 public:
  static constexpr int kLanes = 8;

  // rest: welded rest positions (x̂); the bases must be those of model.predictor_min / _max.
  // rhs_row: per welded vertex, its row of the right-hand side (−1 for anchors).
  TriangleKernel(const TorqueModel& model, const PredictorBasis& min, const PredictorBasis& max, const std::vector<Vec3>& rest,
                 const std::vector<int32_t>& rhs_row);

  // zmin, zmax: the pose features in each basis (rank entries each). y: current positions of the
  // welded vertices (LBS) as packed rows (x, y, z, 0; read by the default formulation only). frames:
  // the paper formulation's per-frame-node rotations (unused by the others). rhs: rhs_rows() packed rows (x, y, z, 0): one per free vertex as rhs_row numbers them,
  // to which each triangle adds its free corners' shares (in ascending triangle order per row), and a
  // last scratch row that takes the anchor corners' shares (garbage: never read it). lbs_face_normal:
  // (y1 − y0) × (y2 − y0) on the LBS positions as a packed row per active triangle k at
  // lbs_face_normal + lbs_face_stride · k, for k < lbs_face_rows() (the count, padded to whole
  // blocks), a by-product of the default formulation's base gradient (untouched by the paper and
  // rest formulations). Allocation-free.
  void run(const double* zmin, const double* zmax, double fr, double fs, const float* y, const Mat3* frames, float* rhs,
           float* lbs_face_normal, size_t lbs_face_stride) const;

  size_t lbs_face_rows() const { return blocks_ * kLanes; }
  size_t rhs_rows() const { return rhs_rows_; }

  // The same step for triangle k in double with the reference functions (its 3 contributions): the
  // fallback, and what the tests hold run() to.
  void reference(size_t k, const double* zmin, const double* zmax, double fr, double fs, const float* y, const Mat3* frames,
                 Vec3* contribution) const;

 private:
  void predict(size_t k, const double* zmin, const double* zmax, double* ymin, double* ymax) const;

  size_t count_ = 0, blocks_ = 0, rhs_rows_ = 0;
  int rank_min_ = 0, rank_max_ = 0;
  // What D's base is: the LBS gradient (lbs-relative), the frame node's rotation (paper) or I (rest).
  enum class Base { LbsGradient, FrameRotation, Identity };
  Base base_ = Base::LbsGradient;
  // Rest-linear: the rotation rows blend linearly with f_r and D = [r]× + S (model/linear_gradient.h),
  // with the identity base; no quaternion series, so no fallback either.
  bool linear_ = false;
  // Per block of kLanes triangles, lane-minor: [block][...][lane]. The last block's unused lanes
  // repeat its first triangle and are never written back.
  std::vector<float> coef_;       // [block][e < rank_min + rank_max][9][lane]
  std::vector<float> vinv_;       // [block][9 (column-major)][lane]
  std::vector<float> edge_;       // [block][corners 0, 1 × 3][lane] (corner 2's is minus their sum)
  std::vector<uint32_t> corner_;  // [block][3][lane] welded vertex indices
  std::vector<int32_t> rhs_row_;  // [block][3][lane] the corner's right-hand-side row (the scratch row: anchor or padding)
  std::vector<uint16_t> frame_;   // [block][lane]
};

}  // namespace tsk
