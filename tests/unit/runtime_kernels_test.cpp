// The CPU runtime's fast paths against their references: the low-rank predictor basis, the
// eight-lane per-triangle kernel (series exp/slerp) with its double fallback, the packed float32
// solve, and the normals rule (rings without a free vertex keep the LBS normal).
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

#include "fit/example_set.h"
#include "model/cholesky_factor.h"
#include "model/rotation.h"
#include "model/pose_features.h"
#include "mesh/normals.h"
#include "runtime/normal_correction.h"
#include "runtime/packed_solve.h"
#include "runtime/predictor_basis.h"
#include "runtime/rotation_blend.h"
#include "runtime/triangle_kernel.h"
#include "synth/limb_samples.h"
#include "util/group_by_key.h"

namespace {

struct Fitted {
  tsk::ExampleSet set;
  tsk::TorqueModel model;
};

const Fitted& fitted(tsk::Formulation formulation) {
  static std::map<tsk::Formulation, Fitted> cache;
  auto it = cache.find(formulation);
  if (it != cache.end()) return it->second;
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("tsk_kernels_" + std::to_string(::getpid()))).string();
  if (!fs::exists(dir + "/manifest.json")) tsk::synth::write_limb_samples(tsk::synth::Limb::Arm, dir, {});
  Fitted f{tsk::load_example_set(dir + "/manifest.json"), {}};
  tsk::FitOptions opt;
  opt.formulation = formulation;
  f.model = tsk::fit_model(f.set, opt);
  return cache.emplace(formulation, std::move(f)).first->second;
}

// Per welded vertex, 1 where its one-ring holds a free vertex (a corner of an active triangle).
std::vector<uint8_t> near_free_region(const tsk::TorqueModel& m) {
  std::vector<uint8_t> near(m.welded_count(), 0);
  for (uint32_t t : m.active_triangles)
    for (uint32_t c : m.triangles[t]) near[c] = 1;
  return near;
}

}  // namespace

// Predictors whose rows span a subspace of the features (as ridge predictors fitted on fewer
// examples than features do): the basis finds its dimension and reproduces every stored entry.
TEST(PredictorBasis, LowRankPredictorsGetTheirRank) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  const size_t na = 60;
  const int F = 19, rank = 5;
  Eigen::MatrixXd V(F, rank), C(9 * na, rank);
  for (int i = 0; i < V.size(); ++i) V.data()[i] = g(rng);
  for (int i = 0; i < C.size(); ++i) C.data()[i] = g(rng);
  const Eigen::MatrixXd A = C * V.transpose();
  std::vector<float> P(9 * F * na);
  for (size_t i = 0; i < 9 * na; ++i)
    for (int f = 0; f < F; ++f) P[i * F + f] = static_cast<float>(A(static_cast<Eigen::Index>(i), f));
  const tsk::PredictorBasis b = tsk::derive_predictor_basis(P, na, F);
  EXPECT_EQ(b.rank, rank);
  EXPECT_LE(b.max_reconstruction_error, tsk::PredictorBasis::kTolerance);
  const double scale = A.cwiseAbs().maxCoeff();
  for (size_t k : {size_t{0}, na / 2, na - 1})  // independent check of some triangles' rows: C_k Vᵀ == P_k
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < F; ++c) {
        double v = 0.0;
        for (int e = 0; e < b.rank; ++e) v += b.coefficients[(k * b.rank + e) * 9 + r] * b.basis[static_cast<size_t>(e) * F + c];
        EXPECT_NEAR(v, P[(9 * k + r) * F + c], 2 * tsk::PredictorBasis::kTolerance * scale);
      }
}

// A fitted model's predictors: whatever basis is derived reproduces them within the tolerance.
TEST(PredictorBasis, FittedPredictorsAreReproduced) {
  const Fitted& f = fitted(tsk::Formulation::LbsRelative);
  const size_t na = f.model.active_triangles.size();
  const int F = f.model.feature_count();
  for (const auto* P : {&f.model.predictor_min, &f.model.predictor_max}) {
    const tsk::PredictorBasis b = tsk::derive_predictor_basis(*P, na, F);
    EXPECT_LE(b.rank, F);
    EXPECT_LE(b.max_reconstruction_error, tsk::PredictorBasis::kTolerance);
  }
}

// Random full-rank predictors have no smaller basis: the identity comes back and is exact.
TEST(PredictorBasis, FullRankPredictorsKeepTheIdentity) {
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  const size_t na = 50;
  const int F = 10;
  std::vector<float> P(9 * F * na);
  for (float& v : P) v = g(rng);
  const tsk::PredictorBasis b = tsk::derive_predictor_basis(P, na, F);
  EXPECT_EQ(b.rank, F);
  EXPECT_EQ(b.coefficients[(3 * F + 2) * 9 + 4], P[(9 * 3 + 4) * F + 2]);
}

// Non-finite predictors (a corrupt asset that reaches the evaluator) keep the identity basis rather than
// a basis fitted to NaNs.
TEST(PredictorBasis, NonFinitePredictorsKeepTheIdentity) {
  const Fitted& f = fitted(tsk::Formulation::LbsRelative);
  std::vector<float> P = f.model.predictor_min;
  P[P.size() / 3] = std::numeric_limits<float>::quiet_NaN();
  const tsk::PredictorBasis b = tsk::derive_predictor_basis(P, f.model.active_triangles.size(), f.model.feature_count());
  EXPECT_EQ(b.rank, f.model.feature_count());
}

// The series path of blend_rotation agrees with quat_exp + slerp_shortest to double precision,
// small angles and large (the fallback), t inside and outside [0, 1].
TEST(RotationBlend, MatchesTheReferenceFunctions) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double scale : {1e-6, 1e-3, 0.05, 0.2, 0.3, 1.5, 3.0}) {
    for (int i = 0; i < 200; ++i) {
      const double a[3] = {scale * u(rng), scale * u(rng), scale * u(rng)};
      const double b[3] = {a[0] + 0.3 * scale * u(rng), a[1] + 0.3 * scale * u(rng), a[2] + 0.3 * scale * u(rng)};
      const double t = 1.5 * u(rng) + 0.5;
      const tsk::Mat3 ref =
          tsk::slerp_shortest(tsk::quat_exp(tsk::Vec3(a[0], a[1], a[2])), tsk::quat_exp(tsk::Vec3(b[0], b[1], b[2])), t).toRotationMatrix();
      EXPECT_LT((tsk::blend_rotation(a, b, t) - ref).cwiseAbs().maxCoeff(), 1e-13) << "scale " << scale << " t " << t;
    }
  }
}

// The eight-lane float32 kernel against its own double reference on every active triangle, both
// formulations (rest-linear included), at the examples' poses and torques beyond the trained range.
TEST(TriangleKernel, LanesMatchTheDoubleReference) {
  for (auto formulation : {tsk::Formulation::LbsRelative, tsk::Formulation::Paper, tsk::Formulation::Rest, tsk::Formulation::RestLinear}) {
    const Fitted& f = fitted(formulation);
    const tsk::TorqueModel& m = f.model;
    const size_t na = m.active_triangles.size();
    const tsk::PredictorBasis bmin = tsk::derive_predictor_basis(m.predictor_min, na, m.feature_count());
    const tsk::PredictorBasis bmax = tsk::derive_predictor_basis(m.predictor_max, na, m.feature_count());
    std::vector<tsk::Vec3> rest(m.welded_count());
    for (size_t v = 0; v < rest.size(); ++v)
      rest[v] = tsk::Vec3(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
    // Every corner gets a row (not only the free ones), so every share is checked.
    std::vector<int32_t> row(m.welded_count());
    for (size_t v = 0; v < row.size(); ++v) row[v] = static_cast<int32_t>(v);
    const tsk::TriangleKernel kernel(m, bmin, bmax, rest, row);
    ASSERT_EQ(kernel.rhs_rows(), m.welded_count() + 1);
    std::vector<float> fast(4 * kernel.rhs_rows()), faces(4 * kernel.lbs_face_rows());
    std::vector<tsk::Vec3> slow(m.welded_count());
    tsk::Vec3 ref[3];
    std::vector<double> x(m.feature_count()), zmin(bmin.rank), zmax(bmax.rank);
    std::vector<tsk::Mat3> frames(m.frame_nodes.size(), tsk::Mat3::Identity());
    std::vector<float> rows(4 * m.welded_count());  // the example's LBS positions as the kernel reads them
    for (size_t i = 0; i < f.set.examples.size(); i += 7) {
      const tsk::Example& e = f.set.examples[i];
      for (size_t v = 0; v < m.welded_count(); ++v)
        for (int c = 0; c < 4; ++c) rows[4 * v + c] = c < 3 ? static_cast<float>(e.lbs[v][c]) : 0.f;
      tsk::pose_features(m.feature_nodes, m.feature_rest_rotation, e.local.data(), x.data());
      bmin.project(x.data(), zmin.data());
      bmax.project(x.data(), zmax.data());
      for (double fr : {0.0, 0.4, 1.0, 1.8}) {
        std::fill(fast.begin(), fast.end(), 0.f);
        std::fill(slow.begin(), slow.end(), tsk::Vec3::Zero());
        kernel.run(zmin.data(), zmax.data(), fr, 1.0 - fr, rows.data(), frames.data(), fast.data(), faces.data(), 4);
        double worst = 0.0, size = 0.0, face_worst = 0.0;
        for (size_t k = 0; k < na; ++k) {
          const tsk::Triangle& t = m.triangles[m.active_triangles[k]];
          kernel.reference(k, zmin.data(), zmax.data(), fr, 1.0 - fr, rows.data(), frames.data(), ref);
          for (int c = 0; c < 3; ++c) slow[t[c]] += ref[c];
          if (formulation == tsk::Formulation::LbsRelative) {
            // The face of the rows the kernel was given (float positions), in double.
            auto p = [&](int c) { return tsk::Vec3(rows[4 * t[c]], rows[4 * t[c] + 1], rows[4 * t[c] + 2]); };
            const tsk::Vec3 n = (p(1) - p(0)).cross(p(2) - p(0));
            face_worst = std::max(face_worst, (tsk::Vec3(faces[4 * k], faces[4 * k + 1], faces[4 * k + 2]) - n).norm() / n.norm());
          }
        }
        for (size_t v = 0; v < slow.size(); ++v) {
          worst = std::max(worst, (tsk::Vec3(fast[4 * v], fast[4 * v + 1], fast[4 * v + 2]) - slow[v]).norm());
          size = std::max(size, slow[v].norm());
          EXPECT_EQ(fast[4 * v + 3], 0.f);
        }
        EXPECT_LT(face_worst, 1e-5);
        EXPECT_GT(size, 0.0);
        EXPECT_LT(worst, 2e-6 * size) << tsk::formulation_name(formulation) << " example " << i << " f_r " << fr;
      }
    }
  }
}

// The packed float32 solve against the double-precision solve on the fitted factor.
TEST(PackedSolver, MatchesTheDoubleSolve) {
  const tsk::TorqueModel& m = fitted(tsk::Formulation::LbsRelative).model;
  const tsk::CholeskyFactor<float> factor = tsk::stored_factor(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> b(3 * factor.n), scratch(3 * factor.n);
  for (double& v : b) v = u(rng);
  std::vector<float> packed(4 * factor.n);
  for (uint32_t i = 0; i < factor.n; ++i)
    for (int c = 0; c < 3; ++c) packed[4 * i + c] = static_cast<float>(b[3 * factor.perm[i] + c]);
  tsk::solve_with_factor(factor, b.data(), scratch.data());
  tsk::PackedSolver(factor).solve(packed.data());
  double worst = 0.0, size = 0.0;
  for (uint32_t i = 0; i < factor.n; ++i)
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(packed[4 * i + c] - b[3 * factor.perm[i] + c]));
      size = std::max(size, std::abs(b[3 * factor.perm[i] + c]));
    }
  EXPECT_GT(size, 0.0);
  EXPECT_LT(worst, 1e-5 * size);
}

// Normals: where no vertex of the ring is free the result is the LBS normal; next to the free region
// the torque model turns it (the maximum-torque bulge is visible in the normals too).
TEST(EvaluatorNormals, LbsNormalAwayFromTheFreeRegionTurnedNearIt) {
  const Fitted& f = fitted(tsk::Formulation::LbsRelative);
  const tsk::TorqueModel& m = f.model;
  tsk::Evaluator ev(m, f.set.rig, f.set.skeleton);
  const size_t nv = f.set.rig.vertex_count();
  std::vector<float> pos(3 * nv), nrm(3 * nv), lpos(3 * nv), lnrm(3 * nv);
  const tsk::Example& e = f.set.examples.back();
  ev.evaluate(e.local.data(), m.torque_max, pos.data(), nrm.data());
  ev.evaluate_lbs(e.local.data(), lpos.data(), lnrm.data());
  const std::vector<uint8_t> near = near_free_region(m);
  double far_worst = 0.0, near_largest = 0.0;
  size_t far = 0;
  for (size_t v = 0; v < nv; ++v) {
    const tsk::Vec3 a(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]), b(lnrm[3 * v], lnrm[3 * v + 1], lnrm[3 * v + 2]);
    EXPECT_NEAR(a.norm(), 1.0, 1e-6);
    if (near[m.weld_map[v]]) {
      near_largest = std::max(near_largest, (a - b).norm());
    } else {
      far_worst = std::max(far_worst, (a - b).norm());
      ++far;
    }
  }
  EXPECT_GT(far, nv / 4);
  EXPECT_LT(far_worst, 1e-6);
  EXPECT_GT(near_largest, 1e-3);
}

// Without a NORMAL attribute the LBS normal starts from the welded bind shape's one-ring normal
// (schemas/README.md step 9): at the rest pose the joint matrices are identities and LBS gives exactly
// those normals; the torque model still only turns them near the free region.
TEST(EvaluatorNormals, WithoutNormalAttributeTheBindShapeOneRingIsUsed) {
  const Fitted& f = fitted(tsk::Formulation::LbsRelative);
  const tsk::TorqueModel& m = f.model;
  tsk::MeshGeometry rig = f.set.rig;
  ASSERT_FALSE(rig.normals.empty());
  rig.normals.clear();
  tsk::Evaluator ev(m, rig, f.set.skeleton);
  const size_t nv = rig.vertex_count();
  std::vector<float> pos(3 * nv), nrm(3 * nv);
  ev.evaluate_lbs(f.set.skeleton.rest_local.data(), pos.data(), nrm.data());
  std::vector<tsk::Vec3> bind(m.welded_count()), ring(m.welded_count());
  for (size_t w = 0; w < bind.size(); ++w) bind[w] = rig.positions[m.representative[w]];
  tsk::vertex_normals(bind.data(), bind.size(), m.triangles, ring.data());
  double worst = 0.0;
  for (size_t v = 0; v < nv; ++v)
    worst = std::max(worst, (tsk::Vec3(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]) - ring[m.weld_map[v]]).norm());
  EXPECT_LT(worst, 1e-5);
  // And the full evaluation: unit normals, LBS ones away from the free region.
  std::vector<float> lpos(3 * nv), lnrm(3 * nv);
  const tsk::Example& e = f.set.examples.back();
  ev.evaluate(e.local.data(), m.torque_max, pos.data(), nrm.data());
  ev.evaluate_lbs(e.local.data(), lpos.data(), lnrm.data());
  const std::vector<uint8_t> near = near_free_region(m);
  for (size_t v = 0; v < nv; ++v) {
    const tsk::Vec3 a(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]), b(lnrm[3 * v], lnrm[3 * v + 1], lnrm[3 * v + 2]);
    EXPECT_NEAR(a.norm(), 1.0, 1e-6);
    if (!near[m.weld_map[v]]) {
      EXPECT_LT((a - b).norm(), 1e-6) << "vertex " << v;
    }
  }
}

// The normals step takes the near vertices' LBS normals at any length (the skinning pass leaves them
// unnormalised): a scaled normal turns to the same unit result, a zero one gives the spec's (0, 0, 1).
TEST(NormalCorrection, NearNormalsOfAnyLengthGiveTheSameUnitResult) {
  const Fitted& f = fitted(tsk::Formulation::LbsRelative);
  const tsk::TorqueModel& m = f.model;
  std::vector<uint32_t> copy_offset, copy_vertex;
  tsk::group_by_key(m.weld_map, m.welded_count(), copy_offset, copy_vertex);
  tsk::NormalCorrection nc(m, copy_offset, copy_vertex, m.active_triangles.size());
  ASSERT_FALSE(nc.near_vertices().empty());
  // LBS rows, and final rows = the example's true shape (the free region moved).
  const tsk::Example& e = f.set.examples.back();
  std::vector<float> lbs(4 * m.welded_count(), 0.f), final_rows(lbs.size(), 0.f);
  for (size_t w = 0; w < m.welded_count(); ++w)
    for (int c = 0; c < 3; ++c) {
      lbs[4 * w + c] = static_cast<float>(e.lbs[w][c]);
      final_rows[4 * w + c] = static_cast<float>(e.shape[w][c]);
    }
  const size_t nv = m.gltf_vertex_count;
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.f, 1.f);
  std::vector<float> unit(3 * nv), scaled(3 * nv);
  for (size_t v = 0; v < nv; ++v) {
    tsk::Vec3 n(g(rng), g(rng), g(rng));
    n.normalize();
    for (int c = 0; c < 3; ++c) {
      unit[3 * v + c] = static_cast<float>(n[c]);
      scaled[3 * v + c] = static_cast<float>(3.7 * n[c]);
    }
  }
  const uint32_t zeroed = copy_vertex[copy_offset[nc.near_vertices().front()]];
  for (int c = 0; c < 3; ++c) scaled[3 * zeroed + c] = 0.f;
  nc.run(final_rows.data(), lbs.data(), false, unit.data());
  nc.run(final_rows.data(), lbs.data(), false, scaled.data());
  double worst = 0.0;
  for (size_t v = 0; v < nv; ++v) {
    if (v == zeroed) continue;
    const tsk::Vec3 a(unit[3 * v], unit[3 * v + 1], unit[3 * v + 2]), b(scaled[3 * v], scaled[3 * v + 1], scaled[3 * v + 2]);
    if (std::abs(b.norm() - 3.7) < 1e-4) continue;  // not near: left as it came
    EXPECT_NEAR(b.norm(), 1.0, 1e-6) << "vertex " << v;
    worst = std::max(worst, (a - b).norm());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(scaled[3 * zeroed], 0.f);
  EXPECT_EQ(scaled[3 * zeroed + 1], 0.f);
  EXPECT_EQ(scaled[3 * zeroed + 2], 1.f);
}
