#include "gpu_evaluator.h"

#include <algorithm>

#include "backend.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

const char* gpu_backend_name(GpuBackend b) { return b == GpuBackend::Vulkan ? "vulkan" : "gl"; }

GpuEvaluator::GpuEvaluator(GpuBackend backend, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton)
    : GpuEvaluator(backend, model, rig, skeleton, pack_gpu_blob(model, rig, skeleton)) {}

GpuEvaluator::GpuEvaluator(GpuBackend backend, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton,
                           const GpuBlob& blob, uint32_t narrow_level)
    : model_(model), rig_(rig), skeleton_(skeleton), blob_(blob) {
  if (blob_.words.size() < gpu::kHeaderWords || blob_.header(gpu::kHdrMagic) != gpu::kMagic ||
      blob_.header(gpu::kHdrVersion) != (model.several_channels() ? gpu::kVersionChannels : gpu::kVersion))
    throw Error("GPU evaluator: the blob is not a torqueskin GPU blob of version " +
                std::to_string(model.several_channels() ? gpu::kVersionChannels : gpu::kVersion) + "; pack it with pack_gpu_blob");
  frame_.assign(blob_.frame_bytes() / 4, 0.0f);
  output_.assign(6ull * model.gltf_vertex_count, 0.0f);
  backend_ = backend == GpuBackend::Vulkan ? make_vulkan_backend(blob_, 4 * output_.size(), narrow_level)
                                           : make_gl_backend(blob_, 4 * output_.size(), narrow_level);
}

GpuEvaluator::~GpuEvaluator() = default;

void GpuEvaluator::evaluate(const Mat4* local, double torque, float* positions, float* normals) {
  if (model_.several_channels())
    throw Error("the model has " + std::to_string(model_.channels.size()) + " torque channels; evaluate it with one torque per channel");
  evaluate(local, &torque, 1, positions, normals);
}

void GpuEvaluator::evaluate(const Mat4* local, const double* torques, size_t count, float* positions, float* normals) {
  gpu_frame_input(blob_, model_, rig_, skeleton_, local, torques, count, scratch_, frame_.data());
  backend_->run(frame_.data(), 4 * frame_.size(), output_.data(), 4 * output_.size());
  const size_t n = 3ull * model_.gltf_vertex_count;
  std::copy(output_.begin(), output_.begin() + static_cast<std::ptrdiff_t>(n), positions);
  if (normals) std::copy(output_.begin() + static_cast<std::ptrdiff_t>(n), output_.end(), normals);
}

std::string GpuEvaluator::device_name() const { return backend_->name(); }
size_t GpuEvaluator::dispatches_per_frame() const { return backend_->dispatches(); }
std::vector<double> GpuEvaluator::pass_ms() const { return backend_->pass_ms(); }

}  // namespace tsk
