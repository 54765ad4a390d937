// Tests for the anchored Poisson reconstruction (Wang, Pulli & Popović 2007 §5; fit/poisson.h).
// Everything is checked against quantities computed here independently of the implementation: the
// energy of poisson.h evaluated directly (its Hessian and gradient by finite differences, exact for a
// quadratic up to round-off), exact deformation gradients of a known smooth map, and brute-force
// incidence lists.
#include "fit/poisson.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace tsk {
namespace {

struct Mesh {
  std::vector<Vec3> x;
  std::vector<Triangle> tris;
};

// Open tube: `rings` circles of `segments` vertices along z; vertex (r, s) is r·segments + s.
Mesh make_cylinder(uint32_t segments, uint32_t rings, double radius = 1.0, double height = 2.0) {
  Mesh m;
  for (uint32_t r = 0; r < rings; ++r) {
    for (uint32_t s = 0; s < segments; ++s) {
      const double phi = 2.0 * M_PI * s / segments;
      m.x.emplace_back(radius * std::cos(phi), radius * std::sin(phi), height * r / (rings - 1));
    }
  }
  for (uint32_t r = 0; r + 1 < rings; ++r) {
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * segments + s, b = r * segments + (s + 1) % segments;
      const uint32_t c = (r + 1) * segments + (s + 1) % segments, d = (r + 1) * segments + s;
      // Alternate the diagonal so the mesh has no preferred direction.
      if ((r + s) % 2 == 0) {
        m.tris.push_back({a, b, c});
        m.tris.push_back({a, c, d});
      } else {
        m.tris.push_back({a, b, d});
        m.tris.push_back({b, c, d});
      }
    }
  }
  return m;
}

// Appends an nx × ny planar grid at `origin` (its vertices follow the existing ones).
void append_grid(Mesh& m, uint32_t nx, uint32_t ny, const Vec3& origin) {
  const uint32_t base = static_cast<uint32_t>(m.x.size());
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) m.x.push_back(origin + Vec3(0.3 * i, 0.25 * j, 0.05 * i * j));
  for (uint32_t j = 0; j + 1 < ny; ++j) {
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      const uint32_t a = base + j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      m.tris.push_back({a, b, c});
      m.tris.push_back({a, c, d});
    }
  }
}

// A smooth map that bends, twists, bulges and shears: far from rigid and from affine.
Vec3 smooth_deformation(const Vec3& p) {
  const double twist = 0.4 * p.z();
  const double bulge = 1.0 + 0.25 * std::sin(1.7 * p.z());
  const double x = bulge * (std::cos(twist) * p.x() - std::sin(twist) * p.y()) + 0.3 * p.z() * p.z();
  const double y = bulge * (std::sin(twist) * p.x() + std::cos(twist) * p.y());
  const double z = 1.1 * p.z() + 0.15 * p.x() * p.y();
  return {x, y, z};
}

// Sumner's frame V = [v1−v0, v2−v0, n/√|n|], computed here rather than through fit/deformation_gradient.
Mat3 frame(const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  const Vec3 e1 = v1 - v0, e2 = v2 - v0, n = e1.cross(e2);
  Mat3 V;
  V.col(0) = e1;
  V.col(1) = e2;
  V.col(2) = n / std::sqrt(n.norm());
  return V;
}

// Exact D_k = Ṽ V⁻¹ for every triangle of the mesh.
std::vector<Mat3> exact_gradients(const Mesh& m, const std::vector<Vec3>& y) {
  std::vector<Mat3> D;
  for (const Triangle& t : m.tris) D.push_back(frame(y[t[0]], y[t[1]], y[t[2]]) * frame(m.x[t[0]], m.x[t[1]], m.x[t[2]]).inverse());
  return D;
}

double rest_area(const Mesh& m, const Triangle& t) { return 0.5 * (m.x[t[1]] - m.x[t[0]]).cross(m.x[t[2]] - m.x[t[0]]).norm(); }

// The energy of poisson.h over all triangles: Σ_k a_k Σ_{edges (i,j)} ‖(y_j − y_i) − D_k (x̂_j − x̂_i)‖².
double energy(const Mesh& m, const std::vector<Mat3>& D, const std::vector<Vec3>& y) {
  double e = 0.0;
  for (size_t k = 0; k < m.tris.size(); ++k) {
    const Triangle& t = m.tris[k];
    const int edges[3][2] = {{0, 1}, {1, 2}, {2, 0}};
    for (const auto& ed : edges) {
      const uint32_t i = t[ed[0]], j = t[ed[1]];
      e += rest_area(m, t) * ((y[j] - y[i]) - D[k] * (m.x[j] - m.x[i])).squaredNorm();
    }
  }
  return e;
}

std::vector<Mat3> active_gradients(const PoissonSystem& s, const std::vector<Mat3>& D_all) {
  std::vector<Mat3> D;
  for (uint32_t k : s.active_triangles) D.push_back(D_all[k]);
  return D;
}

// Full reconstruction: anchors keep `y`, free vertices come from the factor.
template <typename Real>
std::vector<Vec3> reconstruct(const PoissonSystem& s, const CholeskyFactor<Real>& factor, const Mesh& m, const std::vector<Mat3>& D_all,
                              const std::vector<Vec3>& y) {
  const std::vector<Mat3> D = active_gradients(s, D_all);
  std::vector<double> b(3 * s.free_vertices.size(), -1.0), scratch(3 * factor.n + 1, 0.0);
  assemble_poisson_rhs(s, m.tris, m.x, D.data(), y.data(), b.data());
  solve_with_factor(factor, b.data(), scratch.data());
  std::vector<Vec3> out = y;
  for (size_t f = 0; f < s.free_vertices.size(); ++f) out[s.free_vertices[f]] = Vec3(b[3 * f], b[3 * f + 1], b[3 * f + 2]);
  return out;
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (size_t v = 0; v < a.size(); ++v) d = std::max(d, (a[v] - b[v]).norm());
  return d;
}

double max_norm(const std::vector<Vec3>& a) {
  double d = 0.0;
  for (const Vec3& v : a) d = std::max(d, v.norm());
  return d;
}

// Dense L_ff as half the finite-difference Hessian of the energy in the x coordinates of the free
// vertices (the energy is the same quadratic form in each coordinate, so this is the whole matrix).
MatX dense_lff_from_energy(const Mesh& m, const std::vector<uint32_t>& free_vertices) {
  const size_t n = free_vertices.size();
  const std::vector<Mat3> D(m.tris.size(), Mat3::Identity());
  const std::vector<Vec3> y0 = m.x;
  const double h = 0.5;
  auto shifted = [&](int i, int j) {
    std::vector<Vec3> y = y0;
    if (i >= 0) y[free_vertices[i]].x() += h;
    if (j >= 0) y[free_vertices[j]].x() += h;
    return energy(m, D, y);
  };
  const double e0 = shifted(-1, -1);
  std::vector<double> ei(n);
  for (size_t i = 0; i < n; ++i) ei[i] = shifted(static_cast<int>(i), -1);
  MatX A(n, n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j <= i; ++j)
      A(i, j) = A(j, i) = 0.5 * (shifted(static_cast<int>(i), static_cast<int>(j)) - ei[i] - ei[j] + e0) / (h * h);
  return A;
}

// The factor's documented structure: sizes, perm a permutation, CSC lower with the diagonal first and
// strictly ascending rows.
void expect_well_formed(const CholeskyFactor<double>& F) {
  ASSERT_EQ(F.perm.size(), F.n);
  ASSERT_EQ(F.col_ptr.size(), F.n + 1u);
  EXPECT_EQ(F.col_ptr[0], 0u);
  ASSERT_EQ(F.row_index.size(), F.col_ptr[F.n]);
  ASSERT_EQ(F.values.size(), F.col_ptr[F.n]);
  std::vector<uint32_t> sorted = F.perm;
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t i = 0; i < F.n; ++i) EXPECT_EQ(sorted[i], i) << "perm is not a permutation of 0..n-1";
  for (uint32_t j = 0; j < F.n; ++j) {
    ASSERT_LT(F.col_ptr[j], F.col_ptr[j + 1]) << "column " << j << " is empty";
    EXPECT_EQ(F.row_index[F.col_ptr[j]], j) << "diagonal not first in column " << j;
    EXPECT_GT(F.values[F.col_ptr[j]], 0.0);
    for (uint32_t p = F.col_ptr[j] + 1; p < F.col_ptr[j + 1]; ++p) {
      EXPECT_GT(F.row_index[p], F.row_index[p - 1]) << "rows not ascending in column " << j;
      EXPECT_LT(F.row_index[p], F.n);
    }
  }
}

MatX dense_L(const CholeskyFactor<double>& F) {
  MatX L = MatX::Zero(F.n, F.n);
  for (uint32_t j = 0; j < F.n; ++j)
    for (uint32_t p = F.col_ptr[j]; p < F.col_ptr[j + 1]; ++p) L(F.row_index[p], j) = F.values[p];
  return L;
}

// True when `message` names vertex `v` as a whole number ("vertex 12", not "vertex 123").
bool names_vertex(const std::string& message, uint32_t v) {
  const std::string key = "vertex " + std::to_string(v);
  for (size_t pos = message.find(key); pos != std::string::npos; pos = message.find(key, pos + 1)) {
    const size_t end = pos + key.size();
    if (end == message.size() || !std::isdigit(static_cast<unsigned char>(message[end]))) return true;
  }
  return false;
}

std::vector<uint8_t> anchor_ring(const Mesh& m, uint32_t segments, uint32_t ring) {
  std::vector<uint8_t> a(m.x.size(), 0);
  for (uint32_t s = 0; s < segments; ++s) a[ring * segments + s] = 1;
  return a;
}

TEST(Poisson, ReproducesSmoothNonRigidDeformationWithDoubleFactor) {
  const uint32_t S = 16, R = 12;
  const Mesh m = make_cylinder(S, R);
  std::vector<Vec3> target;
  for (const Vec3& p : m.x) target.push_back(smooth_deformation(p));
  const std::vector<Mat3> D = exact_gradients(m, target);
  // The test is not vacuous: the map moves vertices far and is not a rotation per triangle.
  ASSERT_GT(max_distance(m.x, target), 0.5);
  double non_rigid = 0.0;
  for (const Mat3& d : D) non_rigid = std::max(non_rigid, (d.transpose() * d - Mat3::Identity()).norm());
  ASSERT_GT(non_rigid, 0.2);

  std::vector<uint8_t> anchor = anchor_ring(m, S, 0);
  anchor[(R - 1) * S + 5] = 1;  // and one scattered anchor on the far end
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  ASSERT_EQ(s.free_vertices.size(), m.x.size() - S - 1);

  std::vector<Vec3> y(m.x.size(), Vec3(1e3, 1e3, 1e3));  // free entries must not be read
  for (size_t v = 0; v < m.x.size(); ++v)
    if (anchor[v]) y[v] = target[v];
  const std::vector<Vec3> out = reconstruct(s, s.factor, m, D, y);
  EXPECT_LT(max_distance(out, target), 1e-9);
}

TEST(Poisson, FloatFactorReproducesToSinglePrecision) {
  const uint32_t S = 40, R = 30;
  const Mesh m = make_cylinder(S, R, 1.0, 4.0);
  std::vector<Vec3> target;
  for (const Vec3& p : m.x) target.push_back(smooth_deformation(p));
  const std::vector<Mat3> D = exact_gradients(m, target);
  const std::vector<uint8_t> anchor = anchor_ring(m, S, 0);  // one end only: the worst-conditioned case
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  const CholeskyFactor<float> F = to_float_factor(s.factor);
  ASSERT_EQ(F.n, s.factor.n);
  EXPECT_EQ(F.perm, s.factor.perm);
  EXPECT_EQ(F.col_ptr, s.factor.col_ptr);
  EXPECT_EQ(F.row_index, s.factor.row_index);
  for (size_t p = 0; p < F.values.size(); ++p) ASSERT_EQ(F.values[p], static_cast<float>(s.factor.values[p]));

  const std::vector<Vec3> out_d = reconstruct(s, s.factor, m, D, target);
  const std::vector<Vec3> out_f = reconstruct(s, F, m, D, target);
  EXPECT_LT(max_distance(out_d, target), 1e-9);
  const double rel = max_distance(out_f, target) / max_norm(target);
  EXPECT_LT(rel, 1e-5);
  EXPECT_GT(rel, 0.0);  // the float path really used float values
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", rel);
  RecordProperty("float_relative_error", text);
}

TEST(Poisson, FactorReproducesDenseMatrixFromTheEnergy) {
  const uint32_t S = 8, R = 6;
  const Mesh m = make_cylinder(S, R);
  std::vector<uint8_t> anchor = anchor_ring(m, S, 0);
  anchor[3 * S + 2] = 1;
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  const CholeskyFactor<double>& F = s.factor;
  expect_well_formed(F);
  ASSERT_EQ(F.n, s.free_vertices.size());

  const MatX A = dense_lff_from_energy(m, s.free_vertices);
  // Sanity of the reference itself: symmetric with the documented diagonal Σ 2 a_k.
  for (size_t f = 0; f < s.free_vertices.size(); ++f) {
    double diag = 0.0;
    for (const Triangle& t : m.tris)
      if (t[0] == s.free_vertices[f] || t[1] == s.free_vertices[f] || t[2] == s.free_vertices[f]) diag += 2.0 * rest_area(m, t);
    EXPECT_NEAR(A(f, f), diag, 1e-10);
  }

  // The permutation must not be its own inverse, else a swapped convention would go unnoticed.
  bool involution = true;
  for (uint32_t i = 0; i < F.n; ++i) involution = involution && F.perm[F.perm[i]] == i;
  ASSERT_FALSE(involution);

  MatX PAPt(F.n, F.n);
  for (uint32_t i = 0; i < F.n; ++i)
    for (uint32_t j = 0; j < F.n; ++j) PAPt(i, j) = A(F.perm[i], F.perm[j]);
  const MatX L = dense_L(F);
  EXPECT_LT((L * L.transpose() - PAPt).cwiseAbs().maxCoeff(), 1e-10 * A.cwiseAbs().maxCoeff());
}

TEST(Poisson, RightHandSideIsMinusHalfTheEnergyGradientAndSolveIsItsMinimiser) {
  const uint32_t S = 10, R = 7;
  const Mesh m = make_cylinder(S, R);
  std::vector<uint8_t> anchor = anchor_ring(m, S, 0);
  for (uint32_t s = 0; s < S; s += 3) anchor[(R - 1) * S + s] = 1;
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);

  // Arbitrary gradients (no mesh fits them exactly) and arbitrary anchor positions.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Mat3> D_all(m.tris.size());
  for (Mat3& d : D_all) d = Mat3::Identity() + 0.5 * Mat3::NullaryExpr([&](Eigen::Index, Eigen::Index) { return u(rng); });
  std::vector<Vec3> y(m.x.size(), Vec3::Zero());
  for (size_t v = 0; v < m.x.size(); ++v)
    if (anchor[v]) y[v] = m.x[v] + Vec3(u(rng), u(rng), u(rng)) * 0.3;

  const std::vector<Mat3> D = active_gradients(s, D_all);
  std::vector<double> b(3 * s.free_vertices.size());
  assemble_poisson_rhs(s, m.tris, m.x, D.data(), y.data(), b.data());

  // ∇_f E = 2 (L_ff y_f − b_f), so at y_f = 0 the right-hand side is −½ ∇_f E (central differences are
  // exact for a quadratic).
  const double h = 0.5;
  double grad_scale = 0.0;
  for (size_t f = 0; f < s.free_vertices.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      std::vector<Vec3> yp = y, ym = y;
      yp[s.free_vertices[f]][c] += h;
      ym[s.free_vertices[f]][c] -= h;
      const double g = (energy(m, D_all, yp) - energy(m, D_all, ym)) / (2.0 * h);
      EXPECT_NEAR(b[3 * f + c], -0.5 * g, 1e-10) << "free vertex " << f << " coordinate " << c;
      grad_scale = std::max(grad_scale, std::abs(g));
    }
  }
  ASSERT_GT(grad_scale, 1.0);

  // The solve is the constrained minimiser: the energy gradient vanishes at the free vertices.
  const std::vector<Vec3> out = reconstruct(s, s.factor, m, D_all, y);
  for (size_t v = 0; v < m.x.size(); ++v)
    if (anchor[v]) {
      EXPECT_EQ(out[v], y[v]);
    }
  for (size_t f = 0; f < s.free_vertices.size(); ++f) {
    for (int c = 0; c < 3; ++c) {
      std::vector<Vec3> yp = out, ym = out;
      yp[s.free_vertices[f]][c] += h;
      ym[s.free_vertices[f]][c] -= h;
      EXPECT_NEAR((energy(m, D_all, yp) - energy(m, D_all, ym)) / (2.0 * h), 0.0, 1e-10 * grad_scale);
    }
  }
}

TEST(Poisson, RigidMotionIsReproduced) {
  const uint32_t S = 12, R = 9;
  const Mesh m = make_cylinder(S, R);
  const Mat3 Rot = Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vec3 t(2.0, -1.0, 0.5);
  std::vector<Vec3> target;
  for (const Vec3& p : m.x) target.push_back(Rot * p + t);
  std::vector<uint8_t> anchor(m.x.size(), 0);
  anchor[0] = anchor[S * 4 + 3] = 1;  // two anchors suffice for a connected mesh
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  const std::vector<Mat3> D(m.tris.size(), Rot);
  EXPECT_LT(max_distance(reconstruct(s, s.factor, m, D, target), target), 1e-12);
  EXPECT_LT(max_distance(reconstruct(s, to_float_factor(s.factor), m, D, target), target), 1e-5 * max_norm(target));
}

TEST(Poisson, ActiveTrianglesAndIncidenceMatchBruteForce) {
  const uint32_t S = 9, R = 6;
  const Mesh m = make_cylinder(S, R);
  std::vector<uint8_t> anchor = anchor_ring(m, S, 0);
  for (uint32_t s = 0; s < S; ++s) anchor[S + s] = 1;  // two anchored rings: a band of all-anchor triangles
  anchor[4 * S + 1] = 1;
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  EXPECT_EQ(s.vertex_count, m.x.size());

  std::vector<uint32_t> free_expected, active_expected;
  for (uint32_t v = 0; v < m.x.size(); ++v)
    if (!anchor[v]) free_expected.push_back(v);
  EXPECT_EQ(s.free_vertices, free_expected);
  ASSERT_EQ(s.free_index.size(), m.x.size());
  for (uint32_t v = 0; v < m.x.size(); ++v) {
    if (anchor[v]) {
      EXPECT_EQ(s.free_index[v], -1);
    } else {
      EXPECT_EQ(s.free_vertices[s.free_index[v]], v);
    }
  }
  for (uint32_t k = 0; k < m.tris.size(); ++k) {
    const Triangle& t = m.tris[k];
    if (!anchor[t[0]] || !anchor[t[1]] || !anchor[t[2]]) active_expected.push_back(k);
  }
  EXPECT_EQ(s.active_triangles, active_expected);
  ASSERT_LT(s.active_triangles.size(), m.tris.size());  // some triangles really are inactive
  ASSERT_EQ(s.area.size(), s.active_triangles.size());
  for (size_t t = 0; t < s.area.size(); ++t) EXPECT_NEAR(s.area[t], rest_area(m, m.tris[s.active_triangles[t]]), 1e-15);

  ASSERT_EQ(s.incidence_offset.size(), s.free_vertices.size() + 1);
  EXPECT_EQ(s.incidence_offset[0], 0u);
  ASSERT_EQ(s.incidence_triangle.size(), s.incidence_offset.back());
  ASSERT_EQ(s.incidence_corner.size(), s.incidence_offset.back());
  for (size_t f = 0; f < s.free_vertices.size(); ++f) {
    std::vector<std::pair<uint32_t, uint8_t>> expected, got;
    for (uint32_t t = 0; t < s.active_triangles.size(); ++t)
      for (uint8_t c = 0; c < 3; ++c)
        if (m.tris[s.active_triangles[t]][c] == s.free_vertices[f]) expected.emplace_back(t, c);
    for (uint32_t e = s.incidence_offset[f]; e < s.incidence_offset[f + 1]; ++e)
      got.emplace_back(s.incidence_triangle[e], s.incidence_corner[e]);
    EXPECT_EQ(got, expected) << "free vertex " << f;
  }
}

TEST(Poisson, BuildIsDeterministic) {
  const Mesh m = make_cylinder(14, 10);
  const std::vector<uint8_t> anchor = anchor_ring(m, 14, 0);
  const PoissonSystem a = build_poisson_system(m.tris, m.x, anchor);
  const PoissonSystem b = build_poisson_system(m.tris, m.x, anchor);
  EXPECT_EQ(a.factor.perm, b.factor.perm);
  EXPECT_EQ(a.factor.col_ptr, b.factor.col_ptr);
  EXPECT_EQ(a.factor.row_index, b.factor.row_index);
  EXPECT_EQ(a.factor.values, b.factor.values);
}

TEST(Poisson, ZeroFreeVerticesGiveAnEmptyFactor) {
  const Mesh m = make_cylinder(6, 3);
  const std::vector<uint8_t> anchor(m.x.size(), 1);
  const PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  EXPECT_EQ(s.factor.n, 0u);
  EXPECT_TRUE(s.free_vertices.empty());
  EXPECT_TRUE(s.active_triangles.empty());
  EXPECT_EQ(s.incidence_offset, std::vector<uint32_t>{0});
  EXPECT_EQ(s.factor.col_ptr, std::vector<uint32_t>{0});
  EXPECT_TRUE(s.factor.perm.empty() && s.factor.row_index.empty() && s.factor.values.empty());
  const CholeskyFactor<float> F = to_float_factor(s.factor);
  EXPECT_EQ(F.n, 0u);
  std::vector<Vec3> y = m.x;
  double dummy = 42.0;
  assemble_poisson_rhs(s, m.tris, m.x, nullptr, y.data(), &dummy);
  solve_with_factor(s.factor, &dummy, nullptr);
  solve_with_factor(F, &dummy, nullptr);
  EXPECT_EQ(dummy, 42.0);
}

TEST(Poisson, ComponentWithoutAnchorsThrowsNamingAVertex) {
  Mesh m;
  append_grid(m, 5, 4, Vec3(0, 0, 0));
  const uint32_t second = static_cast<uint32_t>(m.x.size());
  append_grid(m, 4, 4, Vec3(5, 0, 0));
  std::vector<uint8_t> anchor(m.x.size(), 0);
  anchor[0] = 1;  // the first patch is pinned, the second is not
  try {
    build_poisson_system(m.tris, m.x, anchor);
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    EXPECT_TRUE(names_vertex(e.what(), second)) << e.what();
  }
  anchor[second + 6] = 1;  // pinning it fixes the system
  EXPECT_NO_THROW(build_poisson_system(m.tris, m.x, anchor));

  // A free vertex in no triangle is a component of its own.
  m.x.push_back(Vec3(9, 9, 9));
  anchor.push_back(0);
  try {
    build_poisson_system(m.tris, m.x, anchor);
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    EXPECT_TRUE(names_vertex(e.what(), static_cast<uint32_t>(m.x.size() - 1))) << e.what();
  }
}

TEST(Poisson, DegenerateActiveTriangleThrowsNamingIt) {
  Mesh m;
  append_grid(m, 4, 3, Vec3(0, 0, 0));
  std::vector<uint8_t> anchor(m.x.size(), 0);
  anchor[0] = 1;
  // A zero-area triangle whose corners are all anchors is inactive and harmless...
  const uint32_t base = static_cast<uint32_t>(m.x.size());
  m.x.push_back(Vec3(0, 0, 0));
  m.x.push_back(Vec3(1, 0, 0));
  m.x.push_back(Vec3(2, 0, 0));
  anchor.insert(anchor.end(), {1, 1, 1});
  m.tris.push_back({base, base + 1, base + 2});
  EXPECT_NO_THROW(build_poisson_system(m.tris, m.x, anchor));
  // ...but with a free corner it is rejected by index.
  anchor[base + 1] = 0;
  m.tris.push_back({4, base + 1, base});  // connects the new free vertex to the grid
  try {
    build_poisson_system(m.tris, m.x, anchor);
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("triangle " + std::to_string(m.tris.size() - 2) + " "), std::string::npos) << what;
  }
}

TEST(Poisson, RejectsMalformedInput) {
  Mesh m;
  append_grid(m, 3, 3, Vec3(0, 0, 0));
  std::vector<uint8_t> anchor(m.x.size(), 0);
  anchor[0] = 1;
  EXPECT_THROW(build_poisson_system(m.tris, m.x, std::vector<uint8_t>(m.x.size() - 1, 1)), Error);
  Mesh bad = m;
  bad.tris.push_back({0, 1, static_cast<uint32_t>(m.x.size())});
  EXPECT_THROW(build_poisson_system(bad.tris, bad.x, anchor), Error);

  PoissonSystem s = build_poisson_system(m.tris, m.x, anchor);
  s.factor.col_ptr.pop_back();
  std::vector<double> b(3 * s.factor.n), scratch(3 * s.factor.n);
  EXPECT_THROW(solve_with_factor(s.factor, b.data(), scratch.data()), Error);
}

}  // namespace
}  // namespace tsk
