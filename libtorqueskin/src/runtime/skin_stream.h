// Linear blend skinning of positions and normals, the one code path behind both the evaluator's
// first step and the LBS baseline `torqueskin bench` compares it with: the same arithmetic per vertex,
// so the benchmark's ratio measures what the torque model adds and nothing else.
//
// A stream skins "source" vertices (glTF vertices for plain LBS; welded vertices, with their
// representative's influences, for the evaluator) and writes each result to its output copies (one
// per glTF vertex; a welded vertex has one per seam copy). Inputs are laid out in source order and
// in double like the rest of the CPU runtime.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/types.h>

#include <cstdint>
#include <vector>

namespace tsk {

struct SkinStream {
  std::vector<uint32_t> influence_offset, influence_joint;  // per source vertex (CSR)
  std::vector<double> influence_weight;
  std::vector<Vec3> bind;                          // per source vertex (bind space)
  std::vector<uint32_t> copy_offset, copy_vertex;  // per source vertex: its output vertices
  std::vector<Vec3> normal;                        // per copy: the bind-space normal N_v
  std::vector<uint32_t> row;                       // per source: its row in `rows` (empty: i)
  size_t unit_normals = 0;                         // sources [0, unit_normals) get unit normals, the later ones M·N_v as is
  size_t positions_end = 0;                        // sources from here on (≥ unit_normals) write no positions: the caller does
};

// sources[i] is the glTF vertex whose position and influences source i uses; its output vertices are
// copy_vertex[copy_offset[i] .. copy_offset[i + 1]). normals: per glTF vertex (N_v). rows: per source,
// its row in skin_stream's `rows` (empty: its index). unit_normals: how many leading sources get unit
// normals; the others' are left unnormalised, for a caller that turns and renormalises them anyway
// (the evaluator's normals step, whose result does not depend on their length). positions_end: the
// sources from there on write no positions (the evaluator's free vertices: the solve writes them).
SkinStream make_skin_stream(const MeshGeometry& rig, const std::vector<uint32_t>& sources, const std::vector<uint32_t>& copy_offset,
                            const std::vector<uint32_t>& copy_vertex, const std::vector<Vec3>& normals, std::vector<uint32_t> rows = {},
                            size_t unit_normals = SIZE_MAX, size_t positions_end = SIZE_MAX);

// joint: the skinning matrices (world · inverse bind). positions, normals: 3 floats per glTF vertex
// (normals may be null). rows: the source vertices' positions as packed rows, 4 floats each, the
// layout the evaluator's later steps read (may be null); x, y, z are written, the pads are left as
// the caller set them (0). linear_parts (may be null): for the sources from positions_end on (those
// the caller positions), the 3×3 part of their blended skinning matrix, L_v of model/vertex_skinning.h,
// 9 doubles row-major each in source order (the rest formulation skins their offsets with it).
// Allocation-free.
void skin_stream(const SkinStream& stream, const std::vector<Mat4>& joint, float* positions, float* normals, float* rows,
                 double* linear_parts = nullptr);

}  // namespace tsk
