#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 7 (rest and rest-linear only) — per free vertex, schemas/README.md Evaluation step 8 for "rest"
// (CPU reference: runtime/rest_offset_skinning.h): the solve gave the rest-space position p; its
// offset from the rest shape is skinned onto the LBS position,
//   y = LBS + L(q) · (L(rest)⁻¹ · (p − x̂)),  L(q) = Σ ω (world · inverse_bind)₃ₓ₃ over the vertex's influences,
// with L(rest)⁻¹ precomputed by the packer (kSecRestSkinInverse). The normals pass then reads y.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           free vertices (0 for the other formulations: no dispatch)
//   1 frame vec4[] read              frame_joints    3 vec4 rows of world(j) · inverse_bind(j) per joint
//   2 work  vec4[] read/write        work_solve      p per factor position (read)
//                                    work_lbs        LBS positions (read); work_positions  y (write)
//                                    sec_solve_vertex, sec_rest, sec_influence_offset, sec_influence,
//                                    sec_rest_skin_inverse
// Dispatch: ceil(free / 64) groups, after the backward solve.
#define TSK_PASS_REST_OFFSET
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(1) readonly buffer Frame { vec4 frame[]; };
BINDING(2) buffer Work { vec4 work[]; };

vec3 blob_vec3(uint w) { return vec3(uintBitsToFloat(blob[w]), uintBitsToFloat(blob[w + 1u]), uintBitsToFloat(blob[w + 2u])); }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  uint v = blob[pc.sec_solve_vertex + i];
  // L(q): the rows of the influences' blended 3×3 (the skin pass's blend, without the translation).
  vec3 r0 = vec3(0.0), r1 = vec3(0.0), r2 = vec3(0.0);
  uint end = blob[pc.sec_influence_offset + v + 1u];
  for (uint e = blob[pc.sec_influence_offset + v]; e < end; ++e) {
    uint j = blob[pc.sec_influence + 2u * e];
    float w = uintBitsToFloat(blob[pc.sec_influence + 2u * e + 1u]);
    r0 += w * frame[pc.frame_joints + 3u * j].xyz;
    r1 += w * frame[pc.frame_joints + 3u * j + 1u].xyz;
    r2 += w * frame[pc.frame_joints + 3u * j + 2u].xyz;
  }
  uint o = pc.sec_rest_skin_inverse + 12u * i;
  mat3 rest_inverse = mat3(blob_vec3(o), blob_vec3(o + 4u), blob_vec3(o + 8u));
  vec3 d = rest_inverse * (work[pc.work_solve + i].xyz - blob_vec3(pc.sec_rest + 4u * v));
  work[pc.work_positions + v] = vec4(work[pc.work_lbs + v].xyz + vec3(dot(r0, d), dot(r1, d), dot(r2, d)), 0.0);
}
