// The body of both solve passes (solve_forward.comp, solve_backward.comp), included after the prelude.
// Factor position i of a level: s = z_i − Σ L z over its (index, value) pairs in sec_factor (a row of L
// forward, a column of L backward, both ascending), then z_i = s / L_ii; the backward solve also
// writes the result into the welded positions (x = Pᵀ w).
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(2) coherent buffer Work { vec4 work[]; };  // coherent: rows of one dispatch read each other across levels

void solve_position(uint i) {
  vec3 s = work[pc.work_solve + i].xyz;
  uint end = blob[pc.sec_factor_ptr + i + 1u];
  for (uint p = blob[pc.sec_factor_ptr + i]; p < end; ++p) {
    uint j = blob[pc.sec_factor + 2u * p];
    s -= uintBitsToFloat(blob[pc.sec_factor + 2u * p + 1u]) * work[pc.work_solve + j].xyz;
  }
  vec4 w = vec4(s * (1.0 / uintBitsToFloat(blob[pc.sec_diagonal + i])), 0.0);
  work[pc.work_solve + i] = w;
#ifdef TSK_PASS_SOLVE_BACKWARD
  work[pc.work_positions + blob[pc.sec_solve_vertex + i]] = w;
#endif
}

void main() {
  if (pc.level_count == 1u) {
    // One wide level, spread over ceil(count / 64) groups.
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    solve_position(blob[pc.sec_level_rows + blob[pc.sec_level_ptr + pc.level] + k]);
    return;
  }
  // A run of narrow levels in one workgroup: the same arithmetic, with a workgroup barrier (and the
  // buffer made visible) between levels instead of a dispatch boundary.
  for (uint l = pc.level; l < pc.level + pc.level_count; ++l) {
    uint end = blob[pc.sec_level_ptr + l + 1u];
    for (uint k = blob[pc.sec_level_ptr + l] + gl_LocalInvocationID.x; k < end; k += gl_WorkGroupSize.x) solve_position(blob[pc.sec_level_rows + k]);
    memoryBarrierBuffer();
    barrier();
  }
}
