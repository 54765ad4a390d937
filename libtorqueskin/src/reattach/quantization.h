// How finely a mesh stores its positions, and the matching tolerance that follows (`torqueskin
// reattach`). Integer POSITION (KHR_mesh_quantization: BYTE/SHORT and unsigned, normalized or not)
// rounds each component to one step of its type; a Draco-quantized POSITION to range / (2^bits − 1)
// (read from the bitstream). Skinning scales that step into world space by the joint matrices
// (gltfpack folds its dequantization into the inverse bind matrices), so the world-space error of a
// rounded vertex is at most ½ step · Σ_k |M e_k| for the largest joint matrix M.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/reattach.h>
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

// The POSITION storage of mesh `mesh` of `model` (every primitive); `file` names it in messages.
// Fills component_type, normalized, quantized and step (the coarsest primitive's, in accessor units;
// Draco's in bind units).
PositionQuantization detect_position_quantization(const tinygltf::Model& model, int mesh, const std::string& file);

// Fills world_step and tolerance: the rounding bound through the rest-pose joint matrices `joints`
// (one per skin joint), plus the error of quantized skin weights at the rest pose (their step times
// the spread of each vertex's joint positions), plus a float32 floor of 1e-5 × `model_diagonal`.
void derive_match_tolerance(PositionQuantization& q, const tinygltf::Model& model, const MeshGeometry& geometry,
                            const std::vector<Mat4>& joints);

}  // namespace tsk
