// The GPU serialisation of a fitted model: one blob of 32-bit words an engine uploads once, read by the
// GLSL runtime (runtime_glsl/). The byte layout (header words, sections, the work and frame buffers)
// is stated in runtime_glsl/host/tsk_layout.h and runtime_glsl/README.md; this packer is the only
// code that writes it. Per frame the engine only fills the small frame buffer (gpu_frame_input).
#pragma once
#include <torqueskin/model.h>

#include <cstdint>
#include <vector>

#include <torqueskin/runtime_glsl/tsk_layout.h>

namespace tsk {

struct MeshGeometry;
struct Skeleton;

struct GpuBlob {
  std::vector<uint32_t> words;  // header + sections; upload as is (words.size() * 4 bytes)
  uint32_t header(gpu::Header h) const { return words[h]; }
  uint32_t section(gpu::Section s) const { return words[gpu::kHdrSection + s]; }
  uint32_t section_words(gpu::Section s) const { return words[gpu::kHdrSection + s + 1] - words[gpu::kHdrSection + s]; }
  size_t bytes() const { return 4 * words.size(); }
  size_t work_bytes() const { return 16ull * words[gpu::kHdrWorkVec4s]; }
  size_t frame_bytes() const { return 16ull * words[gpu::kHdrInVec4s]; }
};

// Packs `model` for the GLSL runtime. `rig` is the skinned mesh's geometry (bind positions and skin
// influences; the vertex count must match the model); `skeleton` the asset's nodes (the rest
// formulation's per-vertex L_v(rest)⁻¹ comes from its rest pose). Builds what the shaders gather over: the
// factor's rows (CSR) for the forward solve, its columns for the backward solve, the level sets of
// both, and the welded one-ring (vertex → incident triangles). Throws tsk::Error when the model and
// mesh disagree or the model exceeds what the layout can address.
GpuBlob pack_gpu_blob(const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton);

struct GpuFrameScratch {
  std::vector<Mat4> world, rest_world;  // per node; sized by the first call
};

// The per-frame input of the GLSL runtime for one pose and torque (one-channel models): fills `frame` (blob.frame_bytes()
// / 4 floats): the torque, the skinning matrices (3 rows per joint), the feature joints' local rotations
// and (paper formulation) the frame nodes' world rotations relative to rest. Allocates nothing after
// the first call with a given `scratch`.
void gpu_frame_input(const GpuBlob& blob, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton, const Mat4* local,
                     double torque, GpuFrameScratch& scratch, float* frame);
// The same with one torque per channel (model.channel_count(), the model's order; as
// Evaluator::evaluate): several channels get one frame vec4 each (τ_k, f_r,k, f_s,k, 0), from the
// blob's channel section (tsk::gpu::channel_frame). Throws tsk::Error when `count` does not match.
void gpu_frame_input(const GpuBlob& blob, const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton, const Mat4* local,
                     const double* torques, size_t count, GpuFrameScratch& scratch, float* frame);

}  // namespace tsk
