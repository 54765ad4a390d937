#version 450
// Pass 5 — forward substitution L z = z over one level of the factor (fit/poisson.cpp
// solve_with_factor, the "Forward" loop), one dispatch per level. Row form (gather):
//   z_i = (z_i − Σ_{j<i} L_ij z_j) / L_ii,  j ascending — the order in which the CPU's column
// sweep subtracts into row i, so the sums round alike. The rows of one level depend only on rows
// of earlier levels (computed on the host by the packer), so they run in parallel; the barrier
// between dispatches orders the levels.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count       rows in this level (level_count 1)
//   2 work  vec4[] read/write        level       the (first) level;  level_count  levels in this dispatch
//                                    work_solve  1 vec4 per factor position
//                                    sec_level_ptr, sec_level_rows, sec_row_ptr, sec_row (column, value
//                                    pairs), sec_diagonal
// Dispatch: a wide level (> 256 rows) alone, ceil(rows / 64) groups; a run of consecutive narrow levels
// as ONE group that steps through them with barrier() (the elimination tree's long thin tail would
// otherwise cost a dispatch per level). In order, a compute→compute barrier after each dispatch.
layout(local_size_x = 64) in;

#ifdef VULKAN
#define BINDING(b) layout(std430, set = 0, binding = b)
#else
#define BINDING(b) layout(std430, binding = b)
#endif
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(2) coherent buffer Work { vec4 work[]; };  // coherent: rows of one dispatch read each other across levels

#define TSK_PARAMS \
  uint count; uint level; uint pos_offset; uint nrm_offset; uint stride; \
  uint work_features; uint work_frames; uint work_positions; uint work_gradients; uint work_solve; \
  uint frame_torque; uint frame_joints; uint frame_features; uint frame_nodes; \
  uint sec_level_ptr; uint sec_level_rows; uint sec_row_ptr; uint sec_row; uint sec_diagonal; \
  uint unused; uint level_count;
#ifdef VULKAN
layout(push_constant) uniform Params { TSK_PARAMS } pc;
#else
layout(std140, binding = 0) uniform Params { TSK_PARAMS } pc;
#endif

void solve_row(uint i) {
  vec3 s = work[pc.work_solve + i].xyz;
  uint end = blob[pc.sec_row_ptr + i + 1u];
  for (uint p = blob[pc.sec_row_ptr + i]; p < end; ++p) {
    uint j = blob[pc.sec_row + 2u * p];
    s -= uintBitsToFloat(blob[pc.sec_row + 2u * p + 1u]) * work[pc.work_solve + j].xyz;
  }
  work[pc.work_solve + i] = vec4(s * (1.0 / uintBitsToFloat(blob[pc.sec_diagonal + i])), 0.0);
}

void main() {
  if (pc.level_count == 1u) {
    // One wide level, spread over ceil(count / 64) groups.
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    solve_row(blob[pc.sec_level_rows + blob[pc.sec_level_ptr + pc.level] + k]);
    return;
  }
  // A run of narrow levels in one workgroup: the same arithmetic, with a workgroup barrier (and the
  // buffer made visible) between levels instead of a dispatch boundary.
  for (uint l = pc.level; l < pc.level + pc.level_count; ++l) {
    uint end = blob[pc.sec_level_ptr + l + 1u];
    for (uint k = blob[pc.sec_level_ptr + l] + gl_LocalInvocationID.x; k < end; k += gl_WorkGroupSize.x) solve_row(blob[pc.sec_level_rows + k]);
    memoryBarrierBuffer();
    barrier();
  }
}
