// Mesh reconstruction from deformation gradients (Wang 2007 §5; the paper §V "Poisson equation"):
//   y = argmin_y Σ_k a_k Σ_{edges (i,j) of k} ‖(y_j − y_i) − D_k (x̂_j − x̂_i)‖²
// with x̂ the rest positions, a_k the rest area, and anchor vertices fixed to given positions (their
// linear-blend-skinning positions) and eliminated. All three edges of each triangle are used (this is
// symmetric in the vertex labelling; with D_k exact the two-edge and three-edge forms agree).
// Normal equations on the free vertices f:  L_ff y_f = b_f, where
//   L_ff[f][f] = Σ_{k ∋ f} 2 a_k,  L_ff[f][g] = −Σ_{k ∋ f,g} a_k   (g free, g ≠ f),
//   b_f = Σ_{k ∋ f} a_k Σ_{o ∈ k, o ≠ f} ( D_k (x̂_f − x̂_o) + [o is an anchor] y_o ).
// L_ff depends only on the rest mesh and the anchor set: it is factored once (sparse Cholesky with an
// AMD fill-reducing ordering); each frame is one right-hand side (3 columns) and two triangular solves.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <vector>

#include "model/cholesky_factor.h"

namespace tsk {
struct TorqueModel;
}

namespace tsk {

using Triangle = std::array<uint32_t, 3>;

struct PoissonSystem {
  uint32_t vertex_count = 0;               // welded vertices
  std::vector<uint32_t> free_vertices;     // welded indices of the free vertices, ascending
  std::vector<int32_t> free_index;         // per welded vertex: its index in free_vertices, or −1 (anchor)
  std::vector<uint32_t> active_triangles;  // indices into the triangle list of the triangles with a free vertex, ascending
  std::vector<double> area;                // per active triangle: a_k (rest area)
  // For the gather-form right-hand side: free vertex f is incident to the active triangles
  // incidence_triangle[incidence_offset[f] .. incidence_offset[f+1]) (indices into active_triangles),
  // at corner incidence_corner[...] (0, 1 or 2) of that triangle.
  std::vector<uint32_t> incidence_offset;  // #free + 1
  std::vector<uint32_t> incidence_triangle;
  std::vector<uint8_t> incidence_corner;
  CholeskyFactor<double> factor;
};

// Builds and factors the system. `anchor[v]` is 1 for anchors (any non-zero counts). Throws tsk::Error
// when the reduced matrix is not positive definite (a connected component without anchors, or a free vertex in no
// triangle), naming a vertex of it; also for a zero-area (or non-finite) active triangle, naming it, an
// out-of-range index, or an anchor mask of the wrong size. Deterministic (AMD ordering).
PoissonSystem build_poisson_system(const std::vector<Triangle>& triangles, const std::vector<Vec3>& rest,
                                   const std::vector<uint8_t>& anchor);

// b (#free × 3, row-major: b[3f + c]) for the given per-active-triangle gradients D (one Mat3 per
// entry of active_triangles) and current positions y of all welded vertices (only anchors are read).
// `triangles` and `rest` must be those the system was built from. Allocation-free.
void assemble_poisson_rhs(const PoissonSystem& system, const std::vector<Triangle>& triangles, const std::vector<Vec3>& rest, const Mat3* D,
                          const Vec3* y, double* b);

// The float32 copy of a factor (what the asset stores).
CholeskyFactor<float> to_float_factor(const CholeskyFactor<double>& factor);

// The model's Poisson fields as the asset stores them (free vertices, active triangles, float32 areas,
// incidence, the float32 factor): what fit writes and reattach rewrites after re-deriving the system.
void store_poisson_system(const PoissonSystem& sys, TorqueModel& model);

}  // namespace tsk
