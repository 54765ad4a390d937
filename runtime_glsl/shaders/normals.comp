#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 8 — per glTF vertex v (welded vertex w), schemas/README.md Evaluation step 9, as
// runtime/skin_stream.h + normal_correction.h: the LBS normal m = normalize(M_w · N_v) (the authored normal
// skinned like the position), turned by the smallest rotation taking the one-ring normal of the LBS
// positions to that of the final positions; then the scatter of position and normal. Rings without a
// free corner (triangle mask 0 throughout) are the same in both, so they keep m without summing.
// Ring sums gather over the packer's vertex → triangle CSR in ascending triangle order: the CPU's
// accumulation order, no atomics. Seam copies recompute the same sums: cheaper than a pass.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob   uint[]  read            count           glTF vertices
//   1 frame  vec4[]  read            frame_joints    3 vec4 rows per skin joint
//   2 work   vec4[]  read            work_positions  final welded positions; work_lbs their LBS copy
//   3 output float[] write           pos_offset, nrm_offset, stride: float v·stride + offset + c
//                                    sec_weld_map, sec_ring_offset, sec_ring, sec_triangle,
//                                    sec_rest_normal, sec_influence_offset, sec_influence
// Dispatch: ceil(glTF vertices / 64) groups. Then a barrier for the engine's vertex input.
#define TSK_PASS_NORMALS
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(1) readonly buffer Frame { vec4 frame[]; };
BINDING(2) readonly buffer Work { vec4 work[]; };
BINDING(3) writeonly buffer Output { float vertex_out[]; };

vec3 position(uint w) { return work[pc.work_positions + w].xyz; }
vec3 lbs_position(uint w) { return work[pc.work_lbs + w].xyz; }

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  uint w = blob[pc.sec_weld_map + v];
  // m: the blended 3×3 of w's influences (the skin pass's) applied to N_v.
  vec3 r0 = vec3(0.0), r1 = vec3(0.0), r2 = vec3(0.0);
  uint iend = blob[pc.sec_influence_offset + w + 1u];
  for (uint e = blob[pc.sec_influence_offset + w]; e < iend; ++e) {
    uint j = blob[pc.sec_influence + 2u * e];
    float wt = uintBitsToFloat(blob[pc.sec_influence + 2u * e + 1u]);
    r0 += wt * frame[pc.frame_joints + 3u * j].xyz;
    r1 += wt * frame[pc.frame_joints + 3u * j + 1u].xyz;
    r2 += wt * frame[pc.frame_joints + 3u * j + 2u].xyz;
  }
  uint nb = pc.sec_rest_normal + 4u * v;
  vec3 rest_n = vec3(uintBitsToFloat(blob[nb]), uintBitsToFloat(blob[nb + 1u]), uintBitsToFloat(blob[nb + 2u]));
  vec3 m = vec3(dot(r0, rest_n), dot(r1, rest_n), dot(r2, rest_n));
  float lm = length(m);
  vec3 n = lm > 0.0 ? m / lm : vec3(0.0, 0.0, 1.0);

  uint end = blob[pc.sec_ring_offset + w + 1u];
  bool near = false;
  for (uint e = blob[pc.sec_ring_offset + w]; e < end; ++e)
    near = near || blob[pc.sec_triangle + 4u * blob[pc.sec_ring + e] + 3u] != 0u;
  if (near) {
    vec3 a = vec3(0.0), b = vec3(0.0);
    for (uint e = blob[pc.sec_ring_offset + w]; e < end; ++e) {
      uint t = pc.sec_triangle + 4u * blob[pc.sec_ring + e];
      vec3 p0 = position(blob[t]), q0 = lbs_position(blob[t]);
      b += cross(position(blob[t + 1u]) - p0, position(blob[t + 2u]) - p0);
      a += cross(lbs_position(blob[t + 1u]) - q0, lbs_position(blob[t + 2u]) - q0);
    }
    float la = length(a), lb = length(b);
    if (la > 0.0 && lb > 0.0) {
      a /= la;
      b /= lb;
      float c = dot(a, b);
      if (1.0 + c > 1e-6) {
        vec3 k = cross(a, b);
        n = normalize(c * n + cross(k, n) + k * (dot(k, n) / (1.0 + c)));
      }
    }
  }
  vec3 p = position(w);
  uint po = pc.pos_offset + pc.stride * v, no = pc.nrm_offset + pc.stride * v;
  for (uint c = 0u; c < 3u; ++c) {
    vertex_out[po + c] = p[c];
    vertex_out[no + c] = n[c];
  }
}
