// The rest-linear formulation (docs/method.md §12): the linear split D = [r]× + S of
// model/linear_gradient.h, and the formulation end to end on the shipped samples: fit, file round
// trip, lint, and the run-time composition (schemas/README.md step 5 for "rest-linear") held to the
// split it was fitted with.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/lint.h>
#include <torqueskin/skeleton.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "fit/example_set.h"
#include "fit/unskinned_shape.h"
#include "model/deformation_gradient.h"
#include "model/linear_gradient.h"
#include "model/vertex_skinning.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

Mat3 random_matrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Mat3 D;
  for (int i = 0; i < 9; ++i) D(i / 3, i % 3) = u(rng);
  return D;
}

}  // namespace

// D → (r, S) → D gives D back for any matrix (not only near-rotations): the split is linear and exact.
TEST(LinearSplit, RoundTripIsExact) {
  std::mt19937 rng(12);
  for (int i = 0; i < 200; ++i) {
    const Mat3 D = random_matrix(rng);
    Vec3 r;
    Vec6 s;
    linear_split(D, r, s);
    EXPECT_LT((linear_compose(r, s) - D).cwiseAbs().maxCoeff(), 1e-15 * 4) << D;
  }
  Vec3 r;
  Vec6 s;
  linear_split(Mat3::Identity(), r, s);  // the identity is r = 0, S = I: the predictors' rest value
  EXPECT_EQ(r, Vec3::Zero());
  EXPECT_EQ(linear_compose(r, s), Mat3::Identity());
}

// What the split approximates: a rigid rotation by θ about a is stored exactly (r = sin θ · a,
// S = I + (cos θ − 1)(I − aaᵀ)), but blending two stored rotations blends the matrices, not the angle:
// halfway between I and the rotation by θ, a vector across the axis shrinks to cos(θ/2) of its
// length where the polar split's slerp keeps it: 0.5% shorter at θ = 0.2 rad, 12% at 1 rad.
TEST(LinearSplit, RigidRotationIsExactButItsBlendShrinks) {
  const Vec3 a = Vec3(1.0, 2.0, -0.5).normalized();
  for (double theta : {0.2, 1.0}) {
    const Mat3 R = Eigen::AngleAxisd(theta, a).toRotationMatrix();
    Vec3 r;
    Vec6 s;
    linear_split(R, r, s);
    EXPECT_NEAR((r - std::sin(theta) * a).norm(), 0.0, 1e-15);
    const Mat3 S = Mat3::Identity() + (std::cos(theta) - 1.0) * (Mat3::Identity() - a * a.transpose());
    EXPECT_LT((linear_compose(r, s) - R).cwiseAbs().maxCoeff(), 1e-15);
    Vec3 r0;
    Vec6 s0;
    linear_split(Mat3::Identity(), r0, s0);
    const Mat3 half = linear_compose(0.5 * (r0 + r), 0.5 * (s0 + s));
    EXPECT_LT((half - 0.5 * (Mat3::Identity() + R)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((linear_compose(r, s) - (S + (R - R.transpose()) / 2)).cwiseAbs().maxCoeff(), 1e-15);
    const Vec3 across = a.unitOrthogonal();
    EXPECT_NEAR((half * across).norm(), std::cos(theta / 2), 1e-12) << "θ = " << theta;
  }
}

namespace {

struct LinearFit {
  ExampleSet set;
  TorqueModel model;
};

const LinearFit& linear_fit(const std::string& sample) {
  static std::map<std::string, LinearFit> cache;
  auto it = cache.find(sample);
  if (it != cache.end()) return it->second;
  LinearFit f{load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/" + sample + "/manifest.json"), {}};
  FitOptions opt;
  opt.formulation = Formulation::RestLinear;
  opt.threads = 2;
  f.model = fit_model(f.set, opt);
  return cache.emplace(sample, std::move(f)).first->second;
}

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tsk_restlin_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// Predictors that give every active triangle the gradient D[k] whatever the pose and torque: its
// linear split in the bias column (the last feature), the same for both torque ends.
void constant_gradients(TorqueModel& m, const std::vector<Mat3>& D) {
  const int F = m.feature_count();
  for (std::vector<float>* P : {&m.predictor_min, &m.predictor_max}) {
    std::fill(P->begin(), P->end(), 0.f);
    for (size_t k = 0; k < m.active_triangles.size(); ++k) {
      Vec3 r;
      Vec6 s;
      linear_split(D[k], r, s);
      for (int row = 0; row < 9; ++row) (*P)[(9 * k + row) * F + F - 1] = static_cast<float>(row < 3 ? r[row] : s[row - 3]);
    }
  }
}

}  // namespace

class RestLinearSample : public ::testing::TestWithParam<const char*> {};

TEST_P(RestLinearSample, RoundTripsThroughTheFileAndLintsClean) {
  const LinearFit& f = linear_fit(GetParam());
  const std::string path = temp_path(std::string(GetParam()) + ".glb");
  write_fitted_asset(f.set.manifest.rig, f.model, path);
  const FittedAsset asset = load_fitted_asset(path);
  EXPECT_EQ(asset.model.formulation, Formulation::RestLinear);
  EXPECT_EQ(asset.model.predictor_min, f.model.predictor_min);
  Evaluator a(f.model, f.set.rig, f.set.skeleton), b(asset.model, asset.geometry, asset.skeleton);
  std::vector<float> pa(3 * f.set.rig.vertex_count()), pb(pa.size()), na(pa.size()), nb(pa.size());
  const Example& e = f.set.examples[f.set.examples.size() / 2];
  a.evaluate(e.local.data(), e.torque, pa.data(), na.data());
  b.evaluate(e.local.data(), e.torque, pb.data(), nb.data());
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(na, nb);
  const LintResult lint = lint_file(path);
  EXPECT_EQ(lint.all_counts[0] + lint.all_counts[1], 0u) << lint.text;  // errors, warnings
}

// The exact un-skinned gradients of an example, stored by the linear split: the rest solve and the
// offset skinning must give back the shape they came from (free vertices; anchors at rest), so the
// run-time composition is the split's inverse (a polar composition R·S of these rows would not be).
TEST_P(RestLinearSample, ExactUnskinnedGradientsReproduceTheShapeTheyCameFrom) {
  const LinearFit& f = linear_fit(GetParam());
  const TorqueModel& m = f.model;
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(f.set);
  std::vector<uint8_t> is_free(m.welded_count(), 0);
  for (uint32_t v : m.free_vertices) is_free[v] = 1;
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  std::vector<Mat4> world, joint;
  for (size_t i = 0; i < f.set.examples.size(); i += 9) {
    const Example& e = f.set.examples[i];
    std::vector<Vec3> u = unskinned_shape(f.set, e, f.set.rest, rest_inverse), target(u.size());
    compute_world(f.set.skeleton, e.local, world);
    joint_matrices(f.set.rig, world, joint);
    for (size_t v = 0; v < u.size(); ++v) {
      if (!is_free[v]) u[v] = f.set.rest[v];
      const Mat3 K = rest_offset_map(f.set.rig, joint.data(), f.set.weld.representative[v], rest_inverse[v]);
      target[v] = e.lbs[v] + K * (u[v] - f.set.rest[v]);
    }
    std::vector<Mat3> D(m.active_triangles.size());
    for (size_t k = 0; k < D.size(); ++k) {
      const Triangle& t = m.triangles[m.active_triangles[k]];
      Mat3 vinv;
      for (int c = 0; c < 9; ++c) vinv(c % 3, c / 3) = m.rest_frame_inverse[9 * k + c];
      D[k] = deformation_gradient(vinv, u[t[0]], u[t[1]], u[t[2]]);
    }
    TorqueModel exact = m;
    constant_gradients(exact, D);
    Evaluator ev(exact, f.set.rig, f.set.skeleton);
    ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
    double worst = 0.0;
    for (size_t v = 0; v < u.size(); ++v) worst = std::max(worst, (ev.welded_positions()[v] - target[v]).norm());
    EXPECT_LT(worst, 1e-5 * f.set.limb_length()) << e.file;
  }
}

// With D = I (r = 0, S = I) the rest solve gives back x̂ and the mesh is exactly LBS.
TEST_P(RestLinearSample, IdentityGradientsGiveExactlyLbs) {
  const LinearFit& f = linear_fit(GetParam());
  TorqueModel model = f.model;
  constant_gradients(model, std::vector<Mat3>(model.active_triangles.size(), Mat3::Identity()));
  Evaluator ev(model, f.set.rig, f.set.skeleton);
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  const Example& e = f.set.examples.back();
  ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
  double worst = 0.0;
  for (size_t v = 0; v < f.set.weld.size(); ++v) worst = std::max(worst, (ev.welded_positions()[v] - e.lbs[v]).norm());
  EXPECT_LT(worst, 1e-5 * f.set.limb_length());
}

INSTANTIATE_TEST_SUITE_P(Samples, RestLinearSample, ::testing::Values("arm", "makehuman_arm"));
