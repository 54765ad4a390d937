#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 2 — linear blend skinning of every welded vertex (runtime/skin_stream.h): anchors keep this
// position; the LBS-relative gradients of pass 3 are relative to it; the normals pass reads the copy.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           welded vertices
//   1 frame vec4[] read              frame_joints    3 vec4 rows of world(j) · inverse_bind(j) per joint
//   2 work  vec4[] write             work_positions  1 vec4 per welded vertex
//                                    sec_bind, sec_influence_offset, sec_influence  (blob words)
//                                    work_lbs        the same positions, kept for the normals pass
// Dispatch: ceil(welded / 64) groups.
#define TSK_PASS_SKIN
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(1) readonly buffer Frame { vec4 frame[]; };
BINDING(2) buffer Work { vec4 work[]; };

vec4 blob_vec4(uint w) {
  return vec4(uintBitsToFloat(blob[w]), uintBitsToFloat(blob[w + 1u]), uintBitsToFloat(blob[w + 2u]), uintBitsToFloat(blob[w + 3u]));
}

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  // Blend the 3×4 matrices first, then transform once (the CPU's order of operations).
  vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
  uint end = blob[pc.sec_influence_offset + v + 1u];
  for (uint e = blob[pc.sec_influence_offset + v]; e < end; ++e) {
    uint j = blob[pc.sec_influence + 2u * e];
    float w = uintBitsToFloat(blob[pc.sec_influence + 2u * e + 1u]);
    r0 += w * frame[pc.frame_joints + 3u * j];
    r1 += w * frame[pc.frame_joints + 3u * j + 1u];
    r2 += w * frame[pc.frame_joints + 3u * j + 2u];
  }
  vec4 p = blob_vec4(pc.sec_bind + 4u * v);  // (x, y, z, 1)
  vec4 y = vec4(dot(r0, p), dot(r1, p), dot(r2, p), 0.0);
  work[pc.work_positions + v] = y;
  work[pc.work_lbs + v] = y;
}
