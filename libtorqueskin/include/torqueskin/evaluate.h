// Evaluating a fitted model at a pose and a torque on the CPU: the reference the GLSL runtime is
// checked against. One frame (the paper Fig. 3, docs/design.md "Data flow of one frame"):
// joint transforms + torque → pose features → LBS (positions and the authored normals) → min/max
// predictors → blend (slerp + linear) → per-triangle gradients → right-hand side → two triangular
// solves → scatter to glTF vertices → the LBS normals turned around the free region
// (schemas/README.md "Evaluation"). LBS and the pose features in double; from the skinned positions on
// float32, as the GPU runtime (the per-triangle step, the solve, the normals). All scratch memory is
// allocated by the constructor: evaluate() never allocates.
#pragma once
#include <torqueskin/model.h>

#include <memory>

namespace tsk {

struct MeshGeometry;
struct Skeleton;

// Wall-clock seconds of each step of the last evaluate(), for profiling (`torqueskin bench --stages`).
struct EvaluatorStageTimes {
  double skeleton = 0.0;         // node world matrices and skinning matrices
  double skinning = 0.0;         // LBS of the welded vertices (positions, normals)
  double features = 0.0;         // pose features, blend weights, frames, predictor coordinates
  double right_hand_side = 0.0;  // the anchors' terms of the Poisson right-hand side
  double triangles = 0.0;        // the per-triangle step: predict, blend, compose, shares
  double solve = 0.0;            // the two triangular solves
  double scatter = 0.0;          // the solution to its welded rows and glTF copies
  double normals = 0.0;          // the normals step
  double total() const { return skeleton + skinning + features + right_hand_side + triangles + solve + scatter + normals; }
};

class Evaluator {
 public:
  // `model` and `rig` (the skinned mesh's geometry) and `skeleton` (the asset's node hierarchy) must
  // outlive the evaluator. Throws tsk::Error when they do not belong together.
  Evaluator(const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton);
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // local: the local transform of every node of the asset (its rest transforms where not animated).
  // torque: in the model's unit (values outside the trained range are clamped through f_r, f_s).
  // positions, normals: 3 floats per glTF vertex (primitives in order), world space. normals may be null.
  // One-channel models only (a model with several torque channels throws tsk::Error).
  void evaluate(const Mat4* local, double torque, float* positions, float* normals);

  // One torque per channel (model.channel_count(), in the model's channel order and units); throws
  // tsk::Error when `count` is not the model's channel count. For one channel, the same as above.
  void evaluate(const Mat4* local, const double* torques, size_t count, float* positions, float* normals);

  // Plain linear blend skinning of every glTF vertex, normals transformed by the blended matrix:
  // the baseline engines run today, for benchmarks and comparisons.
  void evaluate_lbs(const Mat4* local, float* positions, float* normals);

  // The same LBS on the welded vertices, as the evaluator's own skinning step: each welded vertex's
  // position is skinned once (its representative's influences) and copied to its glTF vertices, whose
  // normals are skinned by that welded vertex's matrix. The fair baseline on heavily split meshes,
  // where evaluate_lbs skins every seam copy again.
  void evaluate_lbs_welded(const Mat4* local, float* positions, float* normals);

  // The welded positions of the last evaluate() (for tests and accuracy measurements).
  const std::vector<Vec3>& welded_positions() const;

  // Stage timing (off by default; when off it costs one predictable branch per step): each
  // evaluate() then records its steps' wall-clock times in stage_times().
  void set_stage_timing(bool on);
  const EvaluatorStageTimes& stage_times() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tsk
