#version 450
// Pass 6 — backward substitution Lᵀ w = z over one level of the factor (fit/poisson.cpp
// solve_with_factor, the "Backward" loop), one dispatch per level, and the scatter x = Pᵀ w into the
// welded positions: factor position j is welded vertex solve_vertex[j].
//   w_j = (z_j − Σ_{i>j} L_ij w_i) / L_jj  — a gather over column j of L, as on the CPU.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           columns in this level (level_count 1)
//   2 work  vec4[] read/write        level           the (first) level;  level_count  levels in this dispatch
//                                    work_solve      1 vec4 per factor position
//                                    work_positions  the free vertices' final positions (write)
//                                    sec_level_ptr, sec_level_rows, sec_col_ptr, sec_col (row, value
//                                    pairs), sec_diagonal, sec_solve_vertex
// Dispatch: a wide level (> 256 columns) alone, ceil(columns / 64) groups; a run of consecutive narrow
// levels as ONE group that steps through them with barrier(). In order, a compute→compute barrier
// after each dispatch.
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
  uint sec_level_ptr; uint sec_level_rows; uint sec_col_ptr; uint sec_col; uint sec_diagonal; \
  uint sec_solve_vertex; uint level_count;
#ifdef VULKAN
layout(push_constant) uniform Params { TSK_PARAMS } pc;
#else
layout(std140, binding = 0) uniform Params { TSK_PARAMS } pc;
#endif

void solve_column(uint j) {
  vec3 s = work[pc.work_solve + j].xyz;
  uint end = blob[pc.sec_col_ptr + j + 1u];
  for (uint p = blob[pc.sec_col_ptr + j]; p < end; ++p) {
    uint i = blob[pc.sec_col + 2u * p];
    s -= uintBitsToFloat(blob[pc.sec_col + 2u * p + 1u]) * work[pc.work_solve + i].xyz;
  }
  vec4 w = vec4(s * (1.0 / uintBitsToFloat(blob[pc.sec_diagonal + j])), 0.0);
  work[pc.work_solve + j] = w;
  work[pc.work_positions + blob[pc.sec_solve_vertex + j]] = w;
}

void main() {
  if (pc.level_count == 1u) {
    // One wide level, spread over ceil(count / 64) groups.
    uint k = gl_GlobalInvocationID.x;
    if (k >= pc.count) return;
    solve_column(blob[pc.sec_level_rows + blob[pc.sec_level_ptr + pc.level] + k]);
    return;
  }
  // A run of narrow levels in one workgroup: the same arithmetic, with a workgroup barrier (and the
  // buffer made visible) between levels instead of a dispatch boundary.
  for (uint l = pc.level; l < pc.level + pc.level_count; ++l) {
    uint end = blob[pc.sec_level_ptr + l + 1u];
    for (uint k = blob[pc.sec_level_ptr + l] + gl_LocalInvocationID.x; k < end; k += gl_WorkGroupSize.x) solve_column(blob[pc.sec_level_rows + k]);
    memoryBarrierBuffer();
    barrier();
  }
}
