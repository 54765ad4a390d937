// The geometry of one mesh node, flattened over its primitives in order (the "glTF vertex" order
// every per-vertex array of this project uses): positions with the default morph weights applied
// (glTF: morph first, then skin), skin influences, inverse bind matrices, triangles.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

struct Skeleton;
using Triangle = std::array<uint32_t, 3>;

struct MeshGeometry {
  int node = -1, mesh = -1, skin = -1;
  std::vector<uint32_t> primitive_offset;  // first vertex of each primitive; last entry = vertex count
  std::vector<Vec3> positions;             // morphed, in the mesh's own (bind) space
  std::vector<Vec3> normals;               // NORMAL when every primitive has it, else empty
  std::vector<Triangle> triangles;         // global vertex indices, TRIANGLES/STRIP/FAN expanded
  // Skin (when the node has one): joint node per skin joint, inverse bind matrices, and per vertex
  // its influences in CSR form (joint = index into `joints`), weights normalised to sum 1.
  std::vector<int> joints;
  std::vector<Mat4> inverse_bind;
  std::vector<uint32_t> influence_offset;
  std::vector<uint16_t> influence_joint;
  std::vector<double> influence_weight;
  size_t renormalized_vertices = 0;  // vertices whose weights did not sum to 1 (±2e-3) and were rescaled

  size_t vertex_count() const { return positions.size(); }
};

// Reads the mesh of `node`. `file` is used in messages. Throws tsk::Error with the JSON pointer of
// what is wrong (missing POSITION, index out of range, a skinned vertex with no weight, ...).
MeshGeometry read_mesh_geometry(const tinygltf::Model& model, int node, const std::string& file);

// The mesh nodes of an asset that have a skin (node indices, ascending).
std::vector<int> skinned_mesh_nodes(const tinygltf::Model& model);

// Skinning matrices: world(joint j) · inverse_bind[j].
void joint_matrices(const MeshGeometry& geometry, const std::vector<Mat4>& world, std::vector<Mat4>& out);

// Linear blend skinning of `rest` (per vertex of the geometry, or of any vertex subset given by
// `vertex_ids`: rest and out then have one entry per id). Allocation-free.
void linear_blend_skin(const MeshGeometry& geometry, const Mat4* joint_matrix, const Vec3* rest, const uint32_t* vertex_ids,
                       size_t count, Vec3* out);

// World-space positions of a mesh node as glTF defines them: skinned nodes by their skin (the node's
// own transform ignored), others by their world matrix.
std::vector<Vec3> world_positions(const MeshGeometry& geometry, const Skeleton& skeleton, const std::vector<Mat4>& world);

}  // namespace tsk
