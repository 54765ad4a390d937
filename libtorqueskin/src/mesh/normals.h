// Vertex normals from the one-ring: the area-weighted sum of the incident face normals (the paper §V
// computes them the same way on the GPU), normalised.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <vector>

namespace tsk {

using Triangle = std::array<uint32_t, 3>;

// positions: #V; triangles index them; out: #V unit normals (zero-area one-rings give (0,0,1)).
// Allocation-free.
void vertex_normals(const Vec3* positions, size_t vertex_count, const std::vector<Triangle>& triangles, Vec3* out);

}  // namespace tsk
