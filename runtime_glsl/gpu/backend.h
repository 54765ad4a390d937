// The per-API half of GpuEvaluator: a device/context, the four buffers, and one frame's submission.
#pragma once
#include <array>
#include <algorithm>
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

// Builds backend B: a default-constructed B, then B::init(blob, output_bytes, narrow_level). If init
// throws half-way, the unique_ptr destroys the B and ~B's cleanup releases what init made (so cleanup
// must cope with a partly built backend).
template <class B>
std::unique_ptr<GpuEvaluator::Backend> make_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
  auto backend = std::make_unique<B>();
  backend->init(blob, output_bytes, narrow_level);
  return backend;
}

// The sizes of the four buffers in binding order (blob, frame, work, output); at least 16 bytes each,
// so an empty section still makes a valid buffer.
inline std::array<size_t, 4> buffer_bytes(const GpuBlob& blob, size_t output_bytes) {
  const size_t sizes[4] = {blob.bytes(), blob.frame_bytes(), blob.work_bytes(), output_bytes};
  std::array<size_t, 4> out{};
  for (int b = 0; b < 4; ++b) out[b] = std::max<size_t>(16, sizes[b]);
  return out;
}

// Output layout used by both: positions (3 floats per glTF vertex), then normals.
std::unique_ptr<GpuEvaluator::Backend> make_vulkan_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level);
std::unique_ptr<GpuEvaluator::Backend> make_gl_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level);

}  // namespace tsk
