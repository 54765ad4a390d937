// Whether a TSK_torque_skinning extension still describes the mesh it sits on: the cheap O(n) checks
// that catch another tool's edits after the fit (a vertex reorder, altered indices, a moved rig).
// The loader (load_fitted_asset) runs them all and refuses a stale extension with lint's code; lint
// runs the triangle check (its weld and rest-position checks are its own, with measurements).
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/model.h>
#include <torqueskin/skeleton.h>

#include <string>

#include "issues/issue_sink.h"

namespace tsk {

// restPositions against the mesh skinned at the rest pose, relative to the bounding-box diagonal of
// restPositions: valid fits match to ~5e-8 (float32 rounding); see docs/lint-codes.md.
inline constexpr double kRestPositionsTolerance = 1e-5;

// TSK_TRIANGLES_MISMATCH: the mesh's triangles, welded (collapsed ones dropped), are the extension's
// triangles in order. `pointer`: of the extension object.
void check_triangles_against_mesh(const TorqueModel& model, const MeshGeometry& geometry, const std::string& pointer, IssueSink& sink);

// Every check, first error reported: the glTF vertex count, the weld map against the bind positions
// (TSK_WELD_POSITION_MISMATCH), the triangles, and restPositions against the mesh skinned at the
// rest pose (TSK_REST_POSITIONS_MISMATCH).
void check_extension_against_mesh(const TorqueModel& model, const MeshGeometry& geometry, const Skeleton& skeleton,
                                  const std::string& pointer, IssueSink& sink);

}  // namespace tsk
