// The core glTF that skinning depends on, checked on the raw JSON with the validator's codes: the
// asset version, the node hierarchy (references, loops, two parents, TRS), meshes and their
// POSITION / JOINTS_n / WEIGHTS_n / indices accessors (formats, counts, index ranges), skins (joints,
// inverse bind matrices: format, count, invertibility, common root), skinned meshes without skins and
// the reverse, and every vertex's joints and weights (the validator's algorithm: index range,
// duplicates, negative weights, float32 sum within its threshold).
#pragma once
#include <cstdint>
#include <vector>

#include "lint/accessor_data.h"

namespace tsk::lint {

struct MeshFacts {
  bool ok = false;             // primitives could be read
  int64_t vertex_count = -1;   // sum of the primitives' POSITION counts (-1 when unknown)
  int64_t triangle_count = 0;  // triangles of TRIANGLES/STRIP/FAN primitives
  bool triangles_only = true;
  bool skinned = false;            // every primitive has JOINTS_0 and WEIGHTS_0
  bool any_joints = false;         // some primitive has JOINTS_n
  bool draco = false;              // some primitive is Draco-compressed
  std::vector<int64_t> positions;  // POSITION accessor per primitive (-1 when missing)
};

struct CoreFacts {
  size_t node_count = 0;
  bool hierarchy_ok = true;                   // a forest: no loop, no node with two parents, references resolve
  std::vector<int64_t> parent;                // per node, -1 for roots
  std::vector<int64_t> node_mesh, node_skin;  // per node, -1 when absent or invalid
  std::vector<MeshFacts> meshes;
  std::vector<std::vector<int64_t>> skin_joints;  // per skin, its joints when valid (else empty)
};

CoreFacts check_core(const json& doc, const GltfData& data, Collector& report);

// The bind-space positions of a mesh (primitives in order) with the instance's morph weights applied
// (`node_weights` when the node has any, else the mesh's: skeleton/morph_weights.h, the loader's
// rule). False when some data is unreadable.
bool mesh_bind_positions(const json& doc, const GltfData& data, const CoreFacts& facts, int64_t mesh, const json* node_weights,
                         std::vector<double>& out);

}  // namespace tsk::lint
