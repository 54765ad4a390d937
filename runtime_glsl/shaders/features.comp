#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 1 — pose features, blend weights and (paper formulation) frame rotations.
// CPU reference: pose_features() (fit/pose_features.cpp), evaluate_blend_polynomial(), the frame loop
// of Evaluator::evaluate(). x_j = log(q_local,j · q_rest,jᵀ), bias x_{F−1} = 1, f_r/f_s = clamp(poly(τ̂)).
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count          feature nodes + frame nodes + 1
//   1 frame vec4[] read              work_features  [0] = (f_r, f_s), then x packed 4 per vec4
//   2 work  vec4[] write             work_frames    3 vec4 (columns) per frame node
//                                    frame_torque, frame_features, frame_nodes  (frame buffer offsets)
//                                    sec_feature_rest  blob words: rest quaternion per feature node
//                                    feature_nodes, frame_node_count, feature_count (F)
//                                    torque_min, torque_max, rotation_blend c0..c3, scale_blend c0..c3,
//                                    feature_stride  3 (θ̃) or 9 (θ̃, then xx yy zz xy xz yz)
// Dispatch: ceil(count / 64) groups (one group in practice).
#define TSK_PASS_FEATURES
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(1) readonly buffer Frame { vec4 frame[]; };
BINDING(2) buffer Work { vec4 work[]; };

vec4 blob_vec4(uint w) {
  return vec4(uintBitsToFloat(blob[w]), uintBitsToFloat(blob[w + 1u]), uintBitsToFloat(blob[w + 2u]), uintBitsToFloat(blob[w + 3u]));
}

// Hamilton product, quaternions as (x, y, z, w).
vec4 quat_mul(vec4 a, vec4 b) {
  return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

// Rotation vector with angle in [0, π] (polar.cpp quat_log): atan keeps precision at both ends.
vec3 quat_log(vec4 q) {
  q = normalize(q);
  if (q.w < 0.0) q = -q;
  float s = length(q.xyz);
  float w = q.w;
  float factor = s < 1e-5 ? 2.0 / w * (1.0 - s * s / (3.0 * w * w)) : 2.0 * atan(s, w) / s;
  return factor * q.xyz;
}

// Eigen's toRotationMatrix for a unit quaternion; columns.
mat3 quat_matrix(vec4 q) {
  float tx = 2.0 * q.x, ty = 2.0 * q.y, tz = 2.0 * q.z;
  float twx = tx * q.w, twy = ty * q.w, twz = tz * q.w;
  float txx = tx * q.x, txy = ty * q.x, txz = tz * q.x;
  float tyy = ty * q.y, tyz = tz * q.y, tzz = tz * q.z;
  return mat3(vec3(1.0 - (tyy + tzz), txy + twz, txz - twy),
              vec3(txy - twz, 1.0 - (txx + tzz), tyz + twx),
              vec3(txz + twy, tyz - twx, 1.0 - (txx + tyy)));
}

void set_feature(uint f, float v) { work[pc.work_features + 1u + f / 4u][f % 4u] = v; }

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  if (i < pc.feature_nodes) {
    vec4 rest = blob_vec4(pc.sec_feature_rest + 4u * i);
    vec4 rel = quat_mul(frame[pc.frame_features + i], vec4(-rest.xyz, rest.w));  // R_local · R_restᵀ
    vec3 t = quat_log(rel);
    uint f = pc.feature_stride * i;
    set_feature(f, t.x);
    set_feature(f + 1u, t.y);
    set_feature(f + 2u, t.z);
    if (pc.feature_stride == 9u) {
      set_feature(f + 3u, t.x * t.x);
      set_feature(f + 4u, t.y * t.y);
      set_feature(f + 5u, t.z * t.z);
      set_feature(f + 6u, t.x * t.y);
      set_feature(f + 7u, t.x * t.z);
      set_feature(f + 8u, t.y * t.z);
    }
  } else if (i < pc.feature_nodes + pc.frame_node_count) {
    uint n = i - pc.feature_nodes;
    mat3 R = quat_matrix(normalize(frame[pc.frame_nodes + n]));
    for (uint c = 0u; c < 3u; ++c) work[pc.work_frames + 3u * n + c] = vec4(R[c], 0.0);
  } else {
    set_feature(pc.feature_count - 1u, 1.0);  // bias
    float tau = (frame[pc.frame_torque].x - pc.torque_min) / (pc.torque_max - pc.torque_min);
    float fr = ((pc.rb3 * tau + pc.rb2) * tau + pc.rb1) * tau + pc.rb0;  // Horner
    float fs = ((pc.sb3 * tau + pc.sb2) * tau + pc.sb1) * tau + pc.sb0;
    work[pc.work_features] = vec4(clamp(fr, 0.0, 1.0), clamp(fs, 0.0, 1.0), 0.0, 0.0);
  }
}
