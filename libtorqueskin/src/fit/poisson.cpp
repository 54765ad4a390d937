// Mesh reconstruction from deformation gradients: assembly, prefactoring and per-frame solve of the
// anchored Poisson system (Wang, Pulli & Popović 2007, "Real-time enveloping with rotational
// regression", §5). The energy, normal equations and factor layout are stated in poisson.h.
#include "fit/poisson.h"

#include <torqueskin/model.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "util/group_by_key.h"

namespace tsk {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

std::string triangle_text(size_t k, const Triangle& t) {
  return "triangle " + std::to_string(k) + " (vertices " + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
         std::to_string(t[2]) + ")";
}

// Union-find with path halving; only used once per build to find components without anchors.
struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t v) {
    while (parent[v] != v) {
      parent[v] = parent[parent[v]];
      v = parent[v];
    }
    return v;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // deterministic root: the smallest index
  }
};

// A free component is pinned iff its connected component of the whole mesh holds an anchor: a path from
// the component to that anchor leaves the component first through an anchor sharing an active triangle
// with it, which adds area to that row's diagonal and makes the restricted Laplacian positive definite.
// Checked before factoring so that the error can name a vertex (a failed Cholesky pivot cannot).
void check_every_component_is_anchored(const std::vector<Triangle>& triangles, const std::vector<uint8_t>& anchor,
                                       const std::vector<uint32_t>& free_vertices) {
  const size_t vertex_count = anchor.size();
  DisjointSets sets(vertex_count);
  std::vector<uint8_t> used(vertex_count, 0);
  for (const Triangle& t : triangles) {
    sets.unite(t[0], t[1]);
    sets.unite(t[0], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  std::vector<uint8_t> root_has_anchor(vertex_count, 0);
  std::vector<uint32_t> component_size(vertex_count, 0);
  for (size_t v = 0; v < vertex_count; ++v) {
    const uint32_t r = sets.find(static_cast<uint32_t>(v));
    ++component_size[r];
    if (anchor[v]) root_has_anchor[r] = 1;
  }
  // free_vertices is ascending, so the first hit is the smallest free vertex of its component.
  for (uint32_t f : free_vertices) {
    if (!used[f]) {
      throw Error("Poisson system: vertex " + std::to_string(f) +
                  " is free but belongs to no triangle, so its position is undetermined; mark it as an anchor or "
                  "remove unreferenced vertices from the welded mesh.");
    }
    const uint32_t r = sets.find(f);
    if (!root_has_anchor[r]) {
      throw Error("Poisson system: the connected component containing vertex " + std::to_string(f) + " (" +
                  std::to_string(component_size[r]) +
                  " vertices) has no anchor vertex, so the gradients fix its shape but not its position (the "
                  "reduced matrix is singular); mark at least one vertex of that component as an anchor.");
    }
  }
}

// The inputs the system can be built from: one anchor flag per vertex, indices the factor can address,
// triangles within the mesh.
void check_poisson_inputs(const std::vector<Triangle>& triangles, size_t vertex_count, const std::vector<uint8_t>& anchor) {
  if (anchor.size() != vertex_count) {
    throw Error("Poisson system: the anchor mask has " + std::to_string(anchor.size()) + " entries but the mesh has " +
                std::to_string(vertex_count) + " welded vertices; pass one flag per welded vertex.");
  }
  if (vertex_count > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    throw Error("Poisson system: the mesh has " + std::to_string(vertex_count) +
                " vertices, more than the 2^31 - 1 the factor's indices can address; split the mesh.");
  }
  for (size_t k = 0; k < triangles.size(); ++k) {
    for (uint32_t v : triangles[k]) {
      if (v >= vertex_count) {
        throw Error("Poisson system: " + triangle_text(k, triangles[k]) + " references vertex " + std::to_string(v) +
                    " but the mesh has only " + std::to_string(vertex_count) + " welded vertices; fix the index buffer.");
      }
    }
  }
}

// The free vertices in ascending order and each vertex's index among them (-1 for anchors).
void number_free_vertices(const std::vector<uint8_t>& anchor, PoissonSystem& s) {
  const size_t vertex_count = anchor.size();
  s.vertex_count = static_cast<uint32_t>(vertex_count);
  s.free_index.assign(vertex_count, -1);
  for (size_t v = 0; v < vertex_count; ++v) {
    if (!anchor[v]) {
      s.free_index[v] = static_cast<int32_t>(s.free_vertices.size());
      s.free_vertices.push_back(static_cast<uint32_t>(v));
    }
  }
}

// Triangles whose three corners are anchors only add a constant to the energy: the others are active,
// with their rest area, which must be positive.
void collect_active_triangles(const std::vector<Triangle>& triangles, const std::vector<Vec3>& rest, PoissonSystem& s) {
  for (size_t k = 0; k < triangles.size(); ++k) {
    const Triangle& t = triangles[k];
    if (s.free_index[t[0]] < 0 && s.free_index[t[1]] < 0 && s.free_index[t[2]] < 0) continue;
    const double area = 0.5 * (rest[t[1]] - rest[t[0]]).cross(rest[t[2]] - rest[t[0]]).norm();
    if (!(area > 0.0) || !std::isfinite(area)) {
      throw Error("Poisson system: " + triangle_text(k, t) +
                  (std::isfinite(area) ? std::string(" has zero rest area") : std::string(" has a non-finite rest position")) +
                  ", so its deformation gradient is undefined; remove degenerate triangles from the rest mesh (weld "
                  "or collapse them) or make all three of its vertices anchors.");
    }
    s.active_triangles.push_back(static_cast<uint32_t>(k));
    s.area.push_back(area);
  }
}

// Incidence CSR by counting sort; filling in active-triangle order keeps each list ascending.
void build_incidence(const std::vector<Triangle>& triangles, PoissonSystem& s) {
  const size_t free_count = s.free_vertices.size();
  s.incidence_offset.assign(free_count + 1, 0);
  for (uint32_t k : s.active_triangles) {
    for (uint32_t v : triangles[k]) {
      if (s.free_index[v] >= 0) ++s.incidence_offset[s.free_index[v] + 1];
    }
  }
  for (size_t f = 0; f < free_count; ++f) s.incidence_offset[f + 1] += s.incidence_offset[f];
  s.incidence_triangle.resize(s.incidence_offset[free_count]);
  s.incidence_corner.resize(s.incidence_offset[free_count]);
  std::vector<uint32_t> cursor(s.incidence_offset.begin(), s.incidence_offset.end() - 1);
  for (size_t t = 0; t < s.active_triangles.size(); ++t) {
    const Triangle& tri = triangles[s.active_triangles[t]];
    for (uint8_t c = 0; c < 3; ++c) {
      const int32_t f = s.free_index[tri[c]];
      if (f < 0) continue;
      s.incidence_triangle[cursor[f]] = static_cast<uint32_t>(t);
      s.incidence_corner[cursor[f]] = c;
      ++cursor[f];
    }
  }
}

// L_ff (both triangles stored; the factorisation reads the lower one).
SparseMatrix free_laplacian(const std::vector<Triangle>& triangles, const PoissonSystem& s) {
  const size_t free_count = s.free_vertices.size();
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(s.active_triangles.size() * 9);
  for (size_t t = 0; t < s.active_triangles.size(); ++t) {
    const Triangle& tri = triangles[s.active_triangles[t]];
    const double a = s.area[t];
    for (int i = 0; i < 3; ++i) {
      const int32_t fi = s.free_index[tri[i]];
      if (fi < 0) continue;
      entries.emplace_back(fi, fi, 2.0 * a);
      for (int j = 0; j < 3; ++j) {
        const int32_t fj = s.free_index[tri[j]];
        if (j != i && fj >= 0) entries.emplace_back(fi, fj, -a);
      }
    }
  }
  SparseMatrix lff(static_cast<int>(free_count), static_cast<int>(free_count));
  lff.setFromTriplets(entries.begin(), entries.end());
  return lff;
}

// Every component is anchored, so a failed factorisation is round-off: areas spanning too many orders of
// magnitude. Names the free vertex with the least incident area as the likeliest culprit.
[[noreturn]] void throw_factorisation_failed(const SparseMatrix& lff, const PoissonSystem& s) {
  const size_t free_count = s.free_vertices.size();
  size_t weakest = 0;
  for (size_t f = 1; f < free_count; ++f) {
    if (lff.coeff(static_cast<int>(f), static_cast<int>(f)) < lff.coeff(static_cast<int>(weakest), static_cast<int>(weakest))) weakest = f;
  }
  throw Error(
      "Poisson system: the sparse Cholesky factorisation failed (the reduced matrix is numerically not "
      "positive definite), near vertex " +
      std::to_string(s.free_vertices[weakest]) +
      "; remove slivers and near-zero-area triangles from the rest mesh or add anchors near that vertex.");
}

using FreeLaplacianLLT = Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

// Eigen's factor in the contract's layout (poisson.h): our permutation convention, CSC columns with
// rows ascending and a positive diagonal first.
void store_factor(const FreeLaplacianLLT& llt, size_t free_count, CholeskyFactor<double>& factor) {
  // Eigen factors P_e · L_ff · P_eᵀ with (P_e v)[indices[i]] = v[i]; our convention (P v)[i] = v[perm[i]]
  // is the same matrix with perm = the indices of P_e⁻¹.
  const auto& pinv = llt.permutationPinv().indices();
  factor.perm.resize(free_count);
  for (size_t i = 0; i < free_count; ++i) factor.perm[i] = static_cast<uint32_t>(pinv[static_cast<Eigen::Index>(i)]);

  const SparseMatrix& l = llt.matrixL().nestedExpression();
  if (static_cast<uint64_t>(l.nonZeros()) > std::numeric_limits<uint32_t>::max()) {
    throw Error("Poisson system: the Cholesky factor has " + std::to_string(l.nonZeros()) +
                " non-zeros, more than 32-bit indices can address; use more anchors or a smaller free region.");
  }
  factor.col_ptr.resize(free_count + 1);
  factor.row_index.reserve(static_cast<size_t>(l.nonZeros()));
  factor.values.reserve(static_cast<size_t>(l.nonZeros()));
  std::vector<std::pair<int, double>> column;
  for (int j = 0; j < l.outerSize(); ++j) {
    column.clear();
    for (SparseMatrix::InnerIterator it(l, j); it; ++it) column.emplace_back(static_cast<int>(it.index()), it.value());
    // Eigen already writes rows ascending with the diagonal first; sorting makes the contract independent of that.
    std::sort(column.begin(), column.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    if (column.empty() || column.front().first != j || !(column.front().second > 0.0)) {
      throw Error("internal: Poisson factor column " + std::to_string(j) + " has no positive diagonal entry; please report this mesh.");
    }
    for (const auto& [row, value] : column) {
      factor.row_index.push_back(static_cast<uint32_t>(row));
      factor.values.push_back(value);
    }
    factor.col_ptr[static_cast<size_t>(j) + 1] = static_cast<uint32_t>(factor.row_index.size());
  }
}

}  // namespace

PoissonSystem build_poisson_system(const std::vector<Triangle>& triangles, const std::vector<Vec3>& rest,
                                   const std::vector<uint8_t>& anchor) {
  check_poisson_inputs(triangles, rest.size(), anchor);
  PoissonSystem s;
  number_free_vertices(anchor, s);
  const size_t free_count = s.free_vertices.size();
  collect_active_triangles(triangles, rest, s);
  check_every_component_is_anchored(triangles, anchor, s.free_vertices);
  build_incidence(triangles, s);

  CholeskyFactor<double>& factor = s.factor;
  factor.n = static_cast<uint32_t>(free_count);
  factor.col_ptr.assign(1, 0);
  if (free_count == 0) return s;

  const SparseMatrix lff = free_laplacian(triangles, s);
  FreeLaplacianLLT llt(lff);
  if (llt.info() != Eigen::Success) throw_factorisation_failed(lff, s);
  store_factor(llt, free_count, factor);
  return s;
}

void assemble_poisson_rhs(const PoissonSystem& system, const std::vector<Triangle>& triangles, const std::vector<Vec3>& rest, const Mat3* D,
                          const Vec3* y, double* b) {
  if (rest.size() != system.vertex_count || (!system.active_triangles.empty() && system.active_triangles.back() >= triangles.size())) {
    throw Error("Poisson right-hand side: the mesh (" + std::to_string(rest.size()) + " vertices, " + std::to_string(triangles.size()) +
                " triangles) is not the one the system was built for (" + std::to_string(system.vertex_count) +
                " vertices); rebuild the system for this mesh.");
  }
  const size_t free_count = system.free_vertices.size();
  for (size_t f = 0; f < free_count; ++f) {
    Vec3 acc = Vec3::Zero();
    for (uint32_t e = system.incidence_offset[f]; e < system.incidence_offset[f + 1]; ++e) {
      const uint32_t t = system.incidence_triangle[e];
      const uint8_t c = system.incidence_corner[e];
      const Triangle& tri = triangles[system.active_triangles[t]];
      const uint32_t v = tri[c], o1 = tri[(c + 1) % 3], o2 = tri[(c + 2) % 3];
      // Σ_o D (x̂_f − x̂_o) = D (2 x̂_f − x̂_o1 − x̂_o2); anchors move to the right-hand side.
      Vec3 term = D[t] * (2.0 * rest[v] - rest[o1] - rest[o2]);
      if (system.free_index[o1] < 0) term += y[o1];
      if (system.free_index[o2] < 0) term += y[o2];
      acc += system.area[t] * term;
    }
    b[3 * f + 0] = acc.x();
    b[3 * f + 1] = acc.y();
    b[3 * f + 2] = acc.z();
  }
}

CholeskyFactor<float> to_float_factor(const CholeskyFactor<double>& factor) {
  if (factor.col_ptr.size() != static_cast<size_t>(factor.n) + 1 || factor.values.size() != factor.col_ptr.back()) {
    throw Error("Poisson factor: the factor's arrays are inconsistent (n = " + std::to_string(factor.n) + ", " +
                std::to_string(factor.col_ptr.size()) + " column pointers, " + std::to_string(factor.values.size()) +
                " values); rebuild it with build_poisson_system.");
  }
  CholeskyFactor<float> out;
  out.n = factor.n;
  out.perm = factor.perm;
  out.col_ptr = factor.col_ptr;
  out.row_index = factor.row_index;
  out.values.resize(factor.values.size());
  for (size_t p = 0; p < factor.values.size(); ++p) out.values[p] = static_cast<float>(factor.values[p]);
  // An overflow, or a diagonal flushed to zero, would make the stored factor unusable (tiny off-diagonal
  // fill flushed to zero is harmless).
  for (size_t p = 0; p < out.values.size(); ++p) {
    if (!std::isfinite(out.values[p])) {
      throw Error("Poisson factor: entry " + std::to_string(p) + " (" + std::to_string(factor.values[p]) +
                  ") overflows float32; rescale the mesh (e.g. to metres) before fitting.");
    }
  }
  for (uint32_t j = 0; j < out.n; ++j) {
    if (!(out.values[out.col_ptr[j]] > 0.0f)) {
      throw Error("Poisson factor: the diagonal of column " + std::to_string(j) + " (" + std::to_string(factor.values[factor.col_ptr[j]]) +
                  ") underflows float32; rescale the mesh (e.g. to metres) before fitting.");
    }
  }
  return out;
}

void store_poisson_system(const PoissonSystem& sys, TorqueModel& model) {
  const CholeskyFactor<float> f32 = to_float_factor(sys.factor);
  model.free_vertices = sys.free_vertices;
  model.active_triangles = sys.active_triangles;
  model.area.assign(sys.area.begin(), sys.area.end());  // float32, as stored
  model.incidence_offset = sys.incidence_offset;
  model.incidence_triangle = sys.incidence_triangle;
  model.incidence_corner = sys.incidence_corner;
  model.factor_n = f32.n;
  model.factor_perm = f32.perm;
  model.factor_col_ptr = f32.col_ptr;
  model.factor_row_index = f32.row_index;
  model.factor_values = f32.values;
}

}  // namespace tsk
