#version 450
#extension GL_GOOGLE_include_directive : require
// Pass 5 — forward substitution L z = z over one level of the factor (fit/poisson.cpp
// solve_with_factor, the "Forward" loop), one dispatch per level. Row form (gather):
//   z_i = (z_i − Σ_{j<i} L_ij z_j) / L_ii,  j ascending — the order in which the CPU's column
// sweep subtracts into row i, so the sums round alike. The rows of one level depend only on rows
// of earlier levels (computed on the host by the packer), so they run in parallel; the barrier
// between dispatches orders the levels. The code is solve.glsl's, shared with pass 6.
//
// Bindings (set 0)                 Push constants / GL uniform block 0 (PassParams)
//   0 blob  uint[] read              count       rows in this level (level_count 1)
//   2 work  vec4[] read/write        level       the (first) level;  level_count  levels in this dispatch
//                                    work_solve  1 vec4 per factor position
//                                    sec_level_ptr, sec_level_rows, sec_factor_ptr, sec_factor (the
//                                    rows: column, value pairs), sec_diagonal
// Dispatch: a wide level (> 256 rows) alone, ceil(rows / 64) groups; a run of consecutive narrow levels
// as ONE group that steps through them with barrier() (the elimination tree's long thin tail would
// otherwise cost a dispatch per level). In order, a compute→compute barrier after each dispatch.
#define TSK_PASS_SOLVE_FORWARD
#include "tsk_prelude.glsl"  // generated from tsk_layout.h: BINDING, workgroup size, pc
#include "solve.glsl"
