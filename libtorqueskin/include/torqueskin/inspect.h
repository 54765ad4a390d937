// What the loader sees in a glTF asset (`torqueskin inspect`): its meshes (primitives, vertex counts
// before and after welding, influences per vertex, morph targets, Draco), skins and their joints (names
// or node indices, parents, how many vertices each one mainly moves), and every warning the loader
// gives — the same code paths `fit` and `synth --from` use, so what inspect reports is what they get.
//
// Input: a .gltf/.glb path (and optionally one skinned mesh node's name or index). Output: an
// AssetInspection (plain counts and labels; per mesh its joints), printable as JSON (inspection_to_json).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace tsk {

struct InspectedJoint {
  int node = -1;
  std::string label;             // 'name' or #index
  int parent_joint = -1;         // index into the skin's joints, −1 when the parent node is not a joint
  size_t dominant_vertices = 0;  // welded vertices (of the inspected mesh) whose largest weight is on it
};

struct InspectedMesh {
  int node = -1, mesh = -1, skin = -1;
  std::string label, mesh_name;
  bool root = true;  // the mesh node has no parent
  size_t primitives = 0, draco_primitives = 0, non_indexed_primitives = 0;
  size_t morph_targets = 0;
  std::vector<double> morph_weights;  // the defaults applied (node's, else the mesh's)
  size_t vertices = 0, welded_vertices = 0, triangles = 0, welded_triangles = 0, collapsed_triangles = 0;
  double weld_tolerance = 0;  // absolute, in the mesh's units
  size_t joint_sets = 0;      // JOINTS_n / WEIGHTS_n pairs
  size_t max_influences = 0;
  double mean_influences = 0;
  std::vector<size_t> influence_histogram;  // [k] = vertices with k non-zero weights
  size_t renormalized_vertices = 0;
  std::vector<std::string> quantized_attributes;  // non-float attributes (KHR_mesh_quantization)
  std::vector<std::string> attributes;
  // World-space bounding box of the rest pose as the commands see it (skinned: skinned at the rest
  // pose, else moved by the node's world transform), so quantized data and its dequantizing node
  // transform or inverse bind matrices are checked together. Empty when the mesh has no vertices.
  std::vector<double> rest_min, rest_max;
  std::vector<InspectedJoint> joints;  // of its skin
  std::string error;                   // non-empty when the mesh could not be read
};

struct AssetInspection {
  std::string file;
  std::string generator;
  std::vector<std::string> extensions_used, extensions_required;
  size_t nodes = 0, named_nodes = 0, matrix_nodes = 0, trs_nodes = 0, sparse_accessors = 0, skins = 0, animations = 0;
  std::vector<InspectedMesh> meshes;  // skinned mesh nodes (all mesh nodes when none is skinned)
  std::vector<std::string> warnings;
};

// Loads and inspects `path`. With `mesh`, only the skinned mesh node of that name (or index) is
// reported; throws tsk::Error listing the candidates when there is none. Throws tsk::Error when the
// file cannot be loaded; a mesh that cannot be read is reported with its error instead.
AssetInspection inspect_asset(const std::string& path, const std::string& mesh = "");

// The inspection as pretty-printed JSON (2-space indent, no trailing newline): `torqueskin inspect --format json`.
std::string inspection_to_json(const AssetInspection& inspection);

}  // namespace tsk
