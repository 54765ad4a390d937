#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 3 — per active triangle: min/max predictors, torque blend, deformation gradient.
// CPU reference: the triangle loop of Evaluator::evaluate() (apply_predictor, quat_exp,
// slerp_shortest, unpack_symmetric, deformation_gradient). Fused in one pass: each stage is
// per-triangle and their intermediates (18 floats) would only round-trip through memory.
//   y_min = P_min x, y_max = P_max x;  R = slerp(exp(y_min[0:3]), exp(y_max[0:3]), f_r);
//   S = sym((1 − f_s) y_min[3:9] + f_s y_max[3:9]);  D = base · R · S, base = D_lbs, the frame or I (rest).
//   rest-linear (model/linear_gradient.h): r = (1 − f_r) y_min[0:3] + f_r y_max[0:3];  D = [r]× + S.
//   several channels (rest-linear only): y = A x + Σ_k [f_r,k rows 0–2, f_s,k rows 3–8] · B_k x over the
//   triangle's (channel, delta) entries, channels ascending; A = predictor_min, no predictor_max. Summed
//   here into one D per triangle, so the RHS gather is unchanged (D enters it linearly).
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           active triangles (0 when nothing is free)
//   1 frame vec4[] read              frame_torque    several channels: (τ_k, f_r,k, f_s,k, 0) per channel
//   2 work  vec4[] read/write        work_features, work_frames, work_positions (read)
//                                    work_gradients  3 vec4 (columns of D) per active triangle
//                                    sec_active, sec_triangle, sec_rest_frame_inverse,
//                                    sec_predictor_min, sec_predictor_max, sec_triangle_frame,
//                                    feature_count (F), formulation (0 LBS-relative, 1 paper, 2 rest, 3 rest-linear)
//                                    channel_count (K, 0: one channel), sec_triangle_channel_offset,
//                                    sec_triangle_channel, sec_channel_delta
// Dispatch: ceil(active / 64) groups.
#define TSK_PASS_GRADIENT
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(1) readonly buffer Frame { vec4 frame[]; };
BINDING(2) buffer Work { vec4 work[]; };

float blob_float(uint w) { return uintBitsToFloat(blob[w]); }

// polar.cpp quat_exp: q = (sin(|r|/2)/|r| · r, cos(|r|/2)), series near 0.
vec4 quat_exp(vec3 r) {
  float angle = length(r);
  float factor = angle < 1e-5 ? 0.5 - angle * angle / 48.0 : sin(0.5 * angle) / angle;
  return vec4(factor * r, cos(0.5 * angle));
}

// polar.cpp slerp_shortest: the shorter arc, the angle from atan (exact for tiny angles).
vec4 slerp_shortest(vec4 a, vec4 b, float t) {
  if (dot(a, b) < 0.0) b = -b;
  float phi = 2.0 * atan(length(a - b), length(a + b));
  float sin_phi = sin(phi);
  vec4 q = sin_phi < 1e-9 ? (1.0 - t) * a + t * b : (sin((1.0 - t) * phi) / sin_phi) * a + (sin(t * phi) / sin_phi) * b;
  return normalize(q);
}

mat3 quat_matrix(vec4 q) {
  float tx = 2.0 * q.x, ty = 2.0 * q.y, tz = 2.0 * q.z;
  float twx = tx * q.w, twy = ty * q.w, twz = tz * q.w;
  float txx = tx * q.x, txy = ty * q.x, txz = tz * q.x;
  float tyy = ty * q.y, tyz = tz * q.y, tzz = tz * q.z;
  return mat3(vec3(1.0 - (tyy + tzz), txy + twz, txz - twy),
              vec3(txy - twz, 1.0 - (txx + tzz), tyz + twx),
              vec3(txz + twy, tyz - twx, 1.0 - (txx + tyy)));
}

float feature(uint f) { return work[pc.work_features + 1u + f / 4u][f % 4u]; }

void main() {
  uint k = gl_GlobalInvocationID.x;
  if (k >= pc.count) return;
  uint F = pc.feature_count;
  float ymin[9], ymax[9];
  bool channels = pc.channel_count > 0u;
  for (uint r = 0u; r < 9u; ++r) {
    float a = 0.0, b = 0.0;
    uint row = (9u * k + r) * F;
    for (uint f = 0u; f < F; ++f) {
      float x = feature(f);
      a += blob_float(pc.sec_predictor_min + row + f) * x;
      if (!channels) b += blob_float(pc.sec_predictor_max + row + f) * x;
    }
    ymin[r] = a;
    ymax[r] = b;
  }
  vec2 blend = channels ? vec2(0.0) : work[pc.work_features].xy;  // (f_r, f_s); several channels: the base at f = 0
  if (channels) {
    // ymax collects Σ_k f_k · B_k x (the blends folded in); the rows are then ymin + ymax.
    uint end = blob[pc.sec_triangle_channel_offset + k + 1u];
    for (uint e = blob[pc.sec_triangle_channel_offset + k]; e < end; ++e) {
      uint c = blob[pc.sec_triangle_channel + 2u * e];
      uint base = pc.sec_channel_delta + 9u * F * blob[pc.sec_triangle_channel + 2u * e + 1u];
      vec2 fc = frame[pc.frame_torque + c].yz;  // (f_r,k, f_s,k)
      for (uint r = 0u; r < 9u; ++r) {
        float d = 0.0;
        for (uint f = 0u; f < F; ++f) d += blob_float(base + r * F + f) * feature(f);
        ymax[r] += (r < 3u ? fc.x : fc.y) * d;
      }
    }
  }
  float s[6];
  for (uint i = 0u; i < 6u; ++i) s[i] = channels ? ymin[3u + i] + ymax[3u + i] : (1.0 - blend.y) * ymin[3u + i] + blend.y * ymax[3u + i];
  mat3 S = mat3(vec3(s[0], s[3], s[4]), vec3(s[3], s[1], s[5]), vec3(s[4], s[5], s[2]));
  uint g = pc.work_gradients + 3u * k;
  if (pc.formulation == 3u) {  // rest-linear: no quaternions; D = S + [r]× (column-major)
    vec3 r = channels ? vec3(ymin[0] + ymax[0], ymin[1] + ymax[1], ymin[2] + ymax[2])
                      : (1.0 - blend.x) * vec3(ymin[0], ymin[1], ymin[2]) + blend.x * vec3(ymax[0], ymax[1], ymax[2]);
    mat3 D = S + mat3(vec3(0.0, r.z, -r.y), vec3(-r.z, 0.0, r.x), vec3(r.y, -r.x, 0.0));
    work[g] = vec4(D[0], 0.0);
    work[g + 1u] = vec4(D[1], 0.0);
    work[g + 2u] = vec4(D[2], 0.0);
    return;
  }
  vec4 q = slerp_shortest(quat_exp(vec3(ymin[0], ymin[1], ymin[2])), quat_exp(vec3(ymax[0], ymax[1], ymax[2])), blend.x);
  mat3 base;
  if (pc.formulation == 0u) {
    // D_lbs = [e1, e2, n/√|n|] · V⁻¹ on the skinned triangle (fit/deformation_gradient.h).
    uint t = blob[pc.sec_active + k];
    vec3 y0 = work[pc.work_positions + blob[pc.sec_triangle + 4u * t]].xyz;
    vec3 y1 = work[pc.work_positions + blob[pc.sec_triangle + 4u * t + 1u]].xyz;
    vec3 y2 = work[pc.work_positions + blob[pc.sec_triangle + 4u * t + 2u]].xyz;
    vec3 e1 = y1 - y0, e2 = y2 - y0, n = cross(e1, e2);
    float len = length(n);
    mat3 V = mat3(e1, e2, len > 0.0 ? n / sqrt(len) : vec3(0.0));
    uint o = pc.sec_rest_frame_inverse + 9u * k;
    mat3 Vinv = mat3(blob_float(o), blob_float(o + 1u), blob_float(o + 2u), blob_float(o + 3u), blob_float(o + 4u),
                     blob_float(o + 5u), blob_float(o + 6u), blob_float(o + 7u), blob_float(o + 8u));
    base = V * Vinv;
  } else if (pc.formulation == 1u) {
    uint i = pc.work_frames + 3u * blob[pc.sec_triangle_frame + k];
    base = mat3(work[i].xyz, work[i + 1u].xyz, work[i + 2u].xyz);
  } else {
    base = mat3(1.0);  // rest: the gradient of the un-skinned shape itself
  }
  mat3 D = base * quat_matrix(q) * S;
  work[g] = vec4(D[0], 0.0);
  work[g + 1u] = vec4(D[1], 0.0);
  work[g + 2u] = vec4(D[2], 0.0);
}
