#version 450
// Pass 7 — per glTF vertex: the welded vertex's one-ring normal (mesh/normals.cpp: area-weighted sum
// of the incident face normals, normalised; (0, 0, 1) for a zero-area ring) and the welded → glTF
// scatter of position and normal (the end of Evaluator::evaluate()). Gather over the packer's
// vertex → triangle CSR in ascending triangle order: the CPU's accumulation order, no atomics.
// Seam vertices (several glTF vertices per welded one) recompute the same sum: cheaper than a pass.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob   uint[]  read            count           glTF vertices
//   2 work   vec4[]  read            work_positions  final welded positions
//   3 output float[] write           pos_offset, nrm_offset, stride: float v·stride + offset + c
//                                    sec_weld_map, sec_ring_offset, sec_ring, sec_triangle
// Dispatch: ceil(glTF vertices / 64) groups. Then a barrier for the engine's vertex input.
layout(local_size_x = 64) in;

#ifdef VULKAN
#define BINDING(b) layout(std430, set = 0, binding = b)
#else
#define BINDING(b) layout(std430, binding = b)
#endif
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(2) readonly buffer Work { vec4 work[]; };
BINDING(3) writeonly buffer Output { float vertex_out[]; };

#define TSK_PARAMS \
  uint count; uint level; uint pos_offset; uint nrm_offset; uint stride; \
  uint work_features; uint work_frames; uint work_positions; uint work_gradients; uint work_solve; \
  uint frame_torque; uint frame_joints; uint frame_features; uint frame_nodes; \
  uint sec_weld_map; uint sec_ring_offset; uint sec_ring; uint sec_triangle;
#ifdef VULKAN
layout(push_constant) uniform Params { TSK_PARAMS } pc;
#else
layout(std140, binding = 0) uniform Params { TSK_PARAMS } pc;
#endif

vec3 position(uint w) { return work[pc.work_positions + w].xyz; }

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  uint w = blob[pc.sec_weld_map + v];
  vec3 n = vec3(0.0);
  uint end = blob[pc.sec_ring_offset + w + 1u];
  for (uint e = blob[pc.sec_ring_offset + w]; e < end; ++e) {
    uint t = pc.sec_triangle + 4u * blob[pc.sec_ring + e];
    vec3 p0 = position(blob[t]);
    n += cross(position(blob[t + 1u]) - p0, position(blob[t + 2u]) - p0);  // |n| = 2 × area
  }
  float len = length(n);
  n = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
  vec3 p = position(w);
  uint po = pc.pos_offset + pc.stride * v, no = pc.nrm_offset + pc.stride * v;
  for (uint c = 0u; c < 3u; ++c) {
    vertex_out[po + c] = p[c];
    vertex_out[no + c] = n[c];
  }
}
