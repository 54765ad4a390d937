// The per-API half of GpuEvaluator: a device/context, the four buffers, and one frame's submission.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "gpu_evaluator.h"

namespace tsk {

struct GpuEvaluator::Backend {
  virtual ~Backend() = default;
  // Uploads `frame` (the frame buffer), runs every pass, waits, copies the output buffer into `output`.
  virtual void run(const float* frame, size_t frame_bytes, float* output, size_t output_bytes) = 0;
  virtual std::string name() const = 0;
  virtual size_t dispatches() const = 0;
  virtual std::vector<double> pass_ms() const { return {}; }
};

// Output layout used by both: positions (3 floats per glTF vertex), then normals.
std::unique_ptr<GpuEvaluator::Backend> make_vulkan_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level);
std::unique_ptr<GpuEvaluator::Backend> make_gl_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level);

}  // namespace tsk
