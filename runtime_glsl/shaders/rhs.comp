#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 4 — right-hand side of the Poisson system in gather form (fit/poisson.cpp
// assemble_poisson_rhs), written already permuted for the factor: z_i = b_{perm[i]}.
//   b_f = Σ_{k ∋ f} a_k ( D_k (2 x̂_f − x̂_o1 − x̂_o2) + [o1 anchor] y_o1 + [o2 anchor] y_o2 ),  y = LBS (rest: x̂)
// One invocation per factor position i; the incident triangles are summed in ascending order, as on the CPU.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           free vertices
//   2 work  vec4[] read/write        work_positions, work_gradients (read); work_solve (write)
//                                    sec_solve_free, sec_incidence_offset, sec_incidence,
//                                    sec_active, sec_triangle, sec_area, sec_rest,
//                                    formulation (2 rest, 3 rest-linear: anchors at x̂)
// Dispatch: ceil(free / 64) groups.
#define TSK_PASS_RHS
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(2) buffer Work { vec4 work[]; };

vec3 rest(uint v) {
  uint w = pc.sec_rest + 4u * v;
  return vec3(uintBitsToFloat(blob[w]), uintBitsToFloat(blob[w + 1u]), uintBitsToFloat(blob[w + 2u]));
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  uint f = blob[pc.sec_solve_free + i];
  vec3 acc = vec3(0.0);
  uint end = blob[pc.sec_incidence_offset + f + 1u];
  for (uint e = blob[pc.sec_incidence_offset + f]; e < end; ++e) {
    uint entry = blob[pc.sec_incidence + e];
    uint k = entry >> 2u, c = entry & 3u;
    uint t = pc.sec_triangle + 4u * blob[pc.sec_active + k];
    uint c1 = (c + 1u) % 3u, c2 = (c + 2u) % 3u;
    uint v = blob[t + c], o1 = blob[t + c1], o2 = blob[t + c2];
    uint free_mask = blob[t + 3u];
    uint g = pc.work_gradients + 3u * k;
    mat3 D = mat3(work[g].xyz, work[g + 1u].xyz, work[g + 2u].xyz);
    vec3 term = D * (2.0 * rest(v) - rest(o1) - rest(o2));
    // Anchors move to the right-hand side: at the LBS of pass 2, or at rest for the rest formulation
    // (its solve runs in rest space).
    bool at_rest = pc.formulation >= 2u;  // rest and rest-linear
    if ((free_mask & (1u << c1)) == 0u) term += at_rest ? rest(o1) : work[pc.work_positions + o1].xyz;
    if ((free_mask & (1u << c2)) == 0u) term += at_rest ? rest(o2) : work[pc.work_positions + o2].xyz;
    acc += uintBitsToFloat(blob[pc.sec_area + k]) * term;
  }
  work[pc.work_solve + i] = vec4(acc, 0.0);
}
