// Welding glTF vertices into the surface the deformation model lives on. glTF primitives split a
// vertex wherever UVs or normals are discontinuous; those copies share a position and must move as one.
// (WeldedMesh is public: <torqueskin/mesh_geometry.h>.)
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/types.h>

#include <array>
#include <vector>

namespace tsk {

// Welds vertices closer than `tolerance_relative` × the bounding-box diagonal (a grid hash, so
// O(n)); welded indices follow the order of first appearance, so the result is deterministic.
WeldedMesh weld_vertices(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, double tolerance_relative = 1e-6);

}  // namespace tsk
