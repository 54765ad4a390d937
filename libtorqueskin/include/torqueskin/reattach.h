// Re-attaching a fitted TSK_torque_skinning model to a rewritten copy of its asset (`torqueskin
// reattach`): after gltfpack, glTF-Transform or a DCC round trip re-ordered, re-split or quantized the
// mesh and dropped the extension, the model is carried over to the new file.
//
// Inputs: `optimized`, the rewritten asset (.glb/.gltf, no extension needed, any quantization or Draco
// compression its loader reads); `fitted`, the asset the model was fitted on (carrying the extension).
// The two are matched by node name (mesh node, skin joints, torque and feature joints) and by position:
// every glTF vertex of the new mesh, skinned at the new file's rest pose, must lie within a tolerance
// derived from its POSITION quantization of exactly one of the model's welded rest positions, every
// welded vertex must receive at least one, and the new mesh's triangles, welded, must be the model's.
// Output: the new asset with the extension on its skinned mesh node, its accessors appended; the mesh
// data kept as the input stores it (Draco-compressed primitives and quantized attributes stay so;
// EXT_meshopt_compression views are written decoded, with a warning: there is no meshopt writer). Per glTF vertex data (weld map,
// representatives) is rebuilt; rest positions and what depends on them (areas, rest frames, factor)
// are recomputed from the new mesh; predictors and blend polynomials are carried over unchanged.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace tsk {

// How the new mesh stores POSITION: what the matching tolerance is derived from.
struct PositionQuantization {
  std::string component_type;  // "FLOAT", "UNSIGNED_SHORT", ... ("mixed" when primitives differ)
  bool normalized = false;
  bool quantized = false;     // an integer component type (KHR_mesh_quantization)
  double step = 0.0;          // the grid step in accessor units (from the type and the data; 0 for FLOAT)
  double world_step = 0.0;    // that step in the skinned (world) space, largest over the skin's joints
  double tolerance = 0.0;     // the matching tolerance used, world units
  double model_diagonal = 0;  // bounding-box diagonal of the model's rest positions
};

struct ReattachSummary {
  PositionQuantization quantization;
  size_t gltf_vertices = 0;           // V of the new mesh
  size_t model_gltf_vertices = 0;     // V of the fitted mesh
  size_t welded_vertices = 0;         // W (unchanged)
  size_t triangles = 0;               // T (unchanged; their order may be new)
  size_t reordered_triangles = 0;     // welded triangles at a new index or with rotated corners
  double max_match_distance = 0.0;    // largest distance of a matched vertex, world units
  double max_rest_shift = 0.0;        // largest change of a rest position, world units
  std::vector<std::string> notes;     // what the writer kept (Draco, quantization)
  std::vector<std::string> warnings;  // loader warnings of either input; what it could not keep (meshopt)
};

struct ReattachOptions {
  // The node of `fitted` carrying the extension (name or index); empty: the only one.
  std::string fitted_node;
  // Match tolerance in world units; 0: derived from the quantization (see the README).
  double tolerance = 0.0;
};

// Writes `output` (.glb/.gltf, atomically, never over an input). Throws tsk::Error
// "FILE: /json/pointer: what is wrong; what to do" when the surface changed (counts of unmatched
// vertices and triangles), a joint is missing or renamed, or the rest pose changed; tsk::FileError
// when a file cannot be read or written.
ReattachSummary reattach_model(const std::string& optimized, const std::string& fitted, const std::string& output,
                               const ReattachOptions& options = {});

}  // namespace tsk
