#version 450
// Pass 6 — backward substitution Lᵀ w = z over one level of the factor (fit/poisson.cpp
// solve_with_factor, the "Backward" loop), one dispatch per level, and the scatter x = Pᵀ w into the
// welded positions: factor position j is welded vertex solve_vertex[j].
//   w_j = (z_j − Σ_{i>j} L_ij w_i) / L_jj  — a gather over column j of L, as on the CPU.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           columns in this level
//   2 work  vec4[] read/write        level           the level
//                                    work_solve      1 vec4 per factor position
//                                    work_positions  the free vertices' final positions (write)
//                                    sec_level_ptr, sec_level_rows, sec_col_ptr, sec_col (row, value
//                                    pairs), sec_diagonal, sec_solve_vertex
// Dispatch: ceil(columns of the level / 64) groups, levels in order, a compute→compute barrier after each.
layout(local_size_x = 64) in;

#ifdef VULKAN
#define BINDING(b) layout(std430, set = 0, binding = b)
#else
#define BINDING(b) layout(std430, binding = b)
#endif
BINDING(0) readonly buffer Blob { uint blob[]; };
BINDING(2) buffer Work { vec4 work[]; };

#define TSK_PARAMS \
  uint count; uint level; uint pos_offset; uint nrm_offset; uint stride; \
  uint work_features; uint work_frames; uint work_positions; uint work_gradients; uint work_solve; \
  uint frame_torque; uint frame_joints; uint frame_features; uint frame_nodes; \
  uint sec_level_ptr; uint sec_level_rows; uint sec_col_ptr; uint sec_col; uint sec_diagonal; \
  uint sec_solve_vertex;
#ifdef VULKAN
layout(push_constant) uniform Params { TSK_PARAMS } pc;
#else
layout(std140, binding = 0) uniform Params { TSK_PARAMS } pc;
#endif

void main() {
  uint k = gl_GlobalInvocationID.x;
  if (k >= pc.count) return;
  uint j = blob[pc.sec_level_rows + blob[pc.sec_level_ptr + pc.level] + k];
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
