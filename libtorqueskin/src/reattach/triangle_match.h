// Which of a model's welded triangles each triangle of a rewritten mesh is (`torqueskin reattach`):
// the same three welded corners, in any order and at any index (optimisers reorder triangles for the
// vertex cache and may rotate their corners).
#pragma once
#include <torqueskin/mesh_geometry.h>

#include <cstdint>
#include <vector>

namespace tsk {

struct TriangleMatch {
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  std::vector<uint32_t> model_triangle;  // per new triangle: the model triangle it is, or kNone
  size_t unmatched_new = 0;              // new triangles that are none of the model's
  size_t unmatched_model = 0;            // model triangles no new triangle is
  size_t moved = 0;                      // matched at another index or with other corner order
};

// The welded triangles of a mesh: `triangles` (glTF vertex indices) through `weld_map`, those whose
// corners weld together dropped (the rule of the extension's `surface.triangles`).
std::vector<Triangle> welded_triangles(const std::vector<Triangle>& triangles, const std::vector<uint32_t>& weld_map);

// Each model triangle is matched at most once; duplicates pair up in index order (deterministic).
TriangleMatch match_triangles(const std::vector<Triangle>& model, const std::vector<Triangle>& rewritten);

}  // namespace tsk
