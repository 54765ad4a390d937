// The geometry of one mesh node, flattened over its primitives in order (the "glTF vertex" order
// every per-vertex array of this project uses): positions with the default morph weights applied
// (glTF: morph first, then skin), skin influences, inverse bind matrices, triangles; and the welded
// surface the deformation model lives on.
//
// Shapes: "glTF vertex" arrays have vertex_count() entries (primitives in order); `world` arrays have
// one Mat4 per node of the asset's Skeleton; joint matrices one per skin joint (`joints.size()`).
// A MeshGeometry comes from load_fitted_asset (fitted_asset.h) or an ExampleSet (examples.h).
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <string>
#include <vector>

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

// Welded glTF vertices: glTF primitives split a vertex wherever UVs or normals are discontinuous;
// those copies share a position and move as one (mesh/weld.cpp welds them).
struct WeldedMesh {
  std::vector<uint32_t> weld_map;         // per glTF vertex: its welded vertex
  std::vector<uint32_t> representative;   // per welded vertex: its first glTF vertex
  std::vector<Triangle> triangles;        // welded triangles (collapsed ones dropped)
  std::vector<uint32_t> source_triangle;  // per welded triangle: index of the glTF triangle it came from
  size_t collapsed_triangles = 0;         // glTF triangles with two corners welded together
  size_t size() const { return representative.size(); }
};

// Skinning matrices: world(joint j) · inverse_bind[j].
void joint_matrices(const MeshGeometry& geometry, const std::vector<Mat4>& world, std::vector<Mat4>& out);

// Linear blend skinning of `rest` (per vertex of the geometry, or of any vertex subset given by
// `vertex_ids`: rest and out then have one entry per id). Allocation-free.
void linear_blend_skin(const MeshGeometry& geometry, const Mat4* joint_matrix, const Vec3* rest, const uint32_t* vertex_ids, size_t count,
                       Vec3* out);

// World-space positions of a mesh node as glTF defines them: skinned nodes by their skin (the node's
// own transform ignored), others by their world matrix.
std::vector<Vec3> world_positions(const MeshGeometry& geometry, const Skeleton& skeleton, const std::vector<Mat4>& world);

}  // namespace tsk
