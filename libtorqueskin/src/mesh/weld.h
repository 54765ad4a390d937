// Welding glTF vertices into the surface the deformation model lives on. glTF primitives split a
// vertex wherever UVs or normals are discontinuous; those copies share a position and must move as one.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <vector>

namespace tsk {

using Triangle = std::array<uint32_t, 3>;

struct WeldedMesh {
  std::vector<uint32_t> weld_map;        // per glTF vertex: its welded vertex
  std::vector<uint32_t> representative;  // per welded vertex: its first glTF vertex
  std::vector<Triangle> triangles;       // welded triangles (collapsed ones dropped)
  std::vector<uint32_t> source_triangle; // per welded triangle: index of the glTF triangle it came from
  size_t collapsed_triangles = 0;        // glTF triangles with two corners welded together
  size_t size() const { return representative.size(); }
};

// Welds vertices closer than `tolerance_relative` × the bounding-box diagonal (a grid hash, so
// O(n)); welded indices follow the order of first appearance, so the result is deterministic.
WeldedMesh weld_vertices(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, double tolerance_relative = 1e-6);

}  // namespace tsk
