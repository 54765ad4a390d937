// Evaluating a fitted model with the GLSL runtime on a real device context: Vulkan (any driver; the
// CPU device, Mesa lavapipe, is picked when present) or OpenGL 4.5 through headless EGL (Mesa
// llvmpipe without a display). The same contract as tsk::Evaluator (torqueskin/evaluate.h), so the
// CLI and the parity tests can swap one for the other. Owns its device, context and buffers; the
// engine-facing pieces it is built from are runtime_glsl/host/tsk_vulkan.h and tsk_gl.h.
#pragma once
#include <torqueskin/model.h>

#include <memory>
#include <string>
#include <vector>

#include <torqueskin/gpu_blob.h>

namespace tsk {

struct MeshGeometry;
struct Skeleton;

enum class GpuBackend { Vulkan, GL };
const char* gpu_backend_name(GpuBackend b);

class GpuEvaluator {
 public:
  // Packs the model (pack_gpu_blob) and uploads it. Throws tsk::Error when no device or context can be
  // created, naming what failed. `model`, `rig` and `skeleton` must outlive the evaluator.
  GpuEvaluator(GpuBackend backend, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton);
  // Uploads `blob` as given instead of packing (tests use it to check that a corrupted blob is caught).
  // narrow_level: solve levels with at most this many rows are chained into one single-workgroup
  // dispatch (0: one dispatch per level; see tsk_layout.h frame_dispatches).
  GpuEvaluator(GpuBackend backend, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton, const GpuBlob& blob,
               uint32_t narrow_level = gpu::kNarrowLevel);
  ~GpuEvaluator();
  GpuEvaluator(const GpuEvaluator&) = delete;
  GpuEvaluator& operator=(const GpuEvaluator&) = delete;

  // As Evaluator::evaluate: one frame, 3 floats per glTF vertex; normals may be null. Blocks until the
  // device has finished (a reference path; an engine overlaps frames instead).
  // One-channel models only (a several-channel model throws tsk::Error, as the CPU's).
  void evaluate(const Mat4* local, double torque, float* positions, float* normals);
  // One torque per channel (model.channel_count(), the model's order; as Evaluator::evaluate).
  void evaluate(const Mat4* local, const double* torques, size_t count, float* positions, float* normals);

  const GpuBlob& blob() const { return blob_; }
  std::string device_name() const;
  size_t dispatches_per_frame() const;
  // Device time of each pass of the last evaluate() in ms (tsk::gpu::Pass order), when the backend
  // has timestamp queries; else empty.
  std::vector<double> pass_ms() const;

  struct Backend;  // implemented per API in vulkan_backend.cpp / gl_backend.cpp

 private:
  const TorqueModel& model_;
  const MeshGeometry& rig_;
  const Skeleton& skeleton_;
  GpuBlob blob_;
  GpuFrameScratch scratch_;
  std::vector<float> frame_, output_;
  std::unique_ptr<Backend> backend_;
};

}  // namespace tsk
