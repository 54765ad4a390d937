#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 6 — backward substitution Lᵀ w = z over one level of the factor (fit/poisson.cpp
// solve_with_factor, the "Backward" loop), one dispatch per level, and the scatter x = Pᵀ w into the
// welded positions: factor position j is welded vertex solve_vertex[j].
//   w_j = (z_j − Σ_{i>j} L_ij w_i) / L_jj  — a gather over column j of L, as on the CPU.
// The code is solve.glsl's, shared with pass 5.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count           columns in this level (level_count 1)
//   2 work  vec4[] read/write        level           the (first) level;  level_count  levels in this dispatch
//                                    work_solve      1 vec4 per factor position
//                                    work_positions  the free vertices' final positions (write)
//                                    sec_level_ptr, sec_level_rows, sec_factor_ptr, sec_factor (the
//                                    columns: row, value pairs), sec_diagonal, sec_solve_vertex
// Dispatch: a wide level (> 256 columns) alone, ceil(columns / 64) groups; a run of consecutive narrow
// levels as ONE group that steps through them with barrier(). In order, a compute→compute barrier
// after each dispatch.
#define TSK_PASS_SOLVE_BACKWARD
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
#include "solve.glsl"
