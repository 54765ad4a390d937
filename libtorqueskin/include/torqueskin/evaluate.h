// Evaluating a fitted model at a pose and a torque on the CPU: the reference the GLSL runtime is
// checked against. One frame (the paper Fig. 3, ARCHITECTURE.md "Data flow of one frame"):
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
  void evaluate(const Mat4* local, double torque, float* positions, float* normals);

  // Plain linear blend skinning of every glTF vertex, normals transformed by the blended matrix:
  // the baseline engines run today, for benchmarks and comparisons.
  void evaluate_lbs(const Mat4* local, float* positions, float* normals);

  // The welded positions of the last evaluate() (for tests and accuracy measurements).
  const std::vector<Vec3>& welded_positions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tsk
