// The rest formulation end to end on the shipped samples (samples/arm, samples/makehuman_arm): fit,
// file round trip, lint, and the run-time evaluation (schemas/README.md steps 5-8 for "rest") held
// to the examples it was fitted on and to LBS.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/lint.h>
#include <torqueskin/skeleton.h>

#include <filesystem>
#include <map>

#include "fit/example_set.h"
#include "fit/polar.h"
#include "fit/unskinned_shape.h"
#include "model/deformation_gradient.h"
#include "model/vertex_skinning.h"
#include "model/rotation.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

struct RestFit {
  ExampleSet set;
  TorqueModel model;
};

const RestFit& rest_fit(const std::string& sample) {
  static std::map<std::string, RestFit> cache;
  auto it = cache.find(sample);
  if (it != cache.end()) return it->second;
  RestFit f{load_example_set(std::string(TSK_SOURCE_DIR) + "/samples/" + sample + "/manifest.json"), {}};
  FitOptions opt;
  opt.formulation = Formulation::Rest;
  opt.threads = 2;
  f.model = fit_model(f.set, opt);
  return cache.emplace(sample, std::move(f)).first->second;
}

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tsk_rest_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// Mean over welded vertices of the squared distance between the evaluator's welded positions and `target`.
double mean_squared(const std::vector<Vec3>& a, const std::vector<Vec3>& target) {
  double sum = 0.0;
  for (size_t v = 0; v < a.size(); ++v) sum += (a[v] - target[v]).squaredNorm();
  return sum / static_cast<double>(a.size());
}

// Predictors that give every active triangle the gradient D[k] whatever the pose and torque: the
// polar factors R, S of D[k] in the bias column (the last feature), the same for both torque ends.
void constant_gradients(TorqueModel& m, const std::vector<Mat3>& D) {
  const int F = m.feature_count();
  for (std::vector<float>* P : {&m.predictor_min, &m.predictor_max}) {
    std::fill(P->begin(), P->end(), 0.f);
    for (size_t k = 0; k < m.active_triangles.size(); ++k) {
      Mat3 R, S;
      polar_decompose(D[k], R, S);
      const Vec3 r = rotation_log(R);
      const Vec6 s = pack_symmetric(S);
      for (int row = 0; row < 9; ++row) (*P)[(9 * k + row) * F + F - 1] = static_cast<float>(row < 3 ? r[row] : s[row - 3]);
    }
  }
}

}  // namespace

class RestSample : public ::testing::TestWithParam<const char*> {};

TEST_P(RestSample, RoundTripsThroughTheFileAndLintsClean) {
  const RestFit& f = rest_fit(GetParam());
  const std::string path = temp_path(std::string(GetParam()) + ".glb");
  write_fitted_asset(f.set.manifest.rig, f.model, path);
  const FittedAsset asset = load_fitted_asset(path);
  EXPECT_EQ(asset.model.formulation, Formulation::Rest);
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

// At the rest pose and the minimum torque the predictions are near the identity: the rest solve gives
// back x̂ nearly, and the skinned offsets are the small differences, so the mesh stays near LBS.
TEST_P(RestSample, RestPoseAtMinimumTorqueIsNearLbs) {
  const RestFit& f = rest_fit(GetParam());
  Evaluator ev(f.model, f.set.rig, f.set.skeleton);
  std::vector<float> pos(3 * f.set.rig.vertex_count()), lbs(pos.size()), nrm(pos.size());
  ev.evaluate(f.set.skeleton.rest_local.data(), f.model.torque_min, pos.data(), nrm.data());
  ev.evaluate_lbs(f.set.skeleton.rest_local.data(), lbs.data(), nullptr);
  double worst = 0.0;
  for (size_t i = 0; i < pos.size(); i += 3)
    worst = std::max(worst, (Vec3(pos[i], pos[i + 1], pos[i + 2]) - Vec3(lbs[i], lbs[i + 1], lbs[i + 2])).norm());
  EXPECT_LT(worst, 1e-2 * f.set.limb_length());
  for (size_t i = 0; i < nrm.size(); i += 3) EXPECT_NEAR(Vec3(nrm[i], nrm[i + 1], nrm[i + 2]).norm(), 1.0, 1e-5);
}

// With D = I everywhere the rest solve reproduces x̂ (the anchors sit at rest), so every free vertex's
// offset is zero and the mesh is exactly LBS at any pose: fails if the anchors were taken at their LBS
// positions or the solve's result were used as a posed position.
TEST_P(RestSample, IdentityGradientsGiveExactlyLbs) {
  const RestFit& f = rest_fit(GetParam());
  TorqueModel model = f.model;
  constant_gradients(model, std::vector<Mat3>(model.active_triangles.size(), Mat3::Identity()));
  Evaluator ev(model, f.set.rig, f.set.skeleton);
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  const Example& e = f.set.examples.back();
  ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
  double worst = 0.0, moved = 0.0;
  for (size_t v = 0; v < f.set.weld.size(); ++v) {
    worst = std::max(worst, (ev.welded_positions()[v] - e.lbs[v]).norm());
    moved = std::max(moved, (e.lbs[v] - f.set.rest[v]).norm());
  }
  EXPECT_LT(worst, 1e-5 * f.set.limb_length());
  EXPECT_GT(moved, 1e-2 * f.set.limb_length());  // the pose is far from rest: K(q) is not the identity
}

INSTANTIATE_TEST_SUITE_P(Samples, RestSample, ::testing::Values("arm", "makehuman_arm"));

// The fitted rest model on its own training examples: far below LBS (the 0.05 × LBS target).
TEST(RestFormulation, TrainingExamplesOfMakehumanArmAreFarBelowLbs) {
  const RestFit& f = rest_fit("makehuman_arm");
  Evaluator ev(f.model, f.set.rig, f.set.skeleton);
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  double model_mse = 0.0, lbs_mse = 0.0;
  for (const Example& e : f.set.examples) {
    ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
    model_mse += mean_squared(ev.welded_positions(), e.shape);
    lbs_mse += mean_squared(e.lbs, e.shape);
  }
  ASSERT_GT(lbs_mse, 0.0);
  const double ratio = model_mse / lbs_mse;
  std::printf("rest formulation, makehuman_arm training examples: MSE / LBS = %.4g\n", ratio);
  EXPECT_LT(ratio, 0.05);
}

// The exact gradients of the un-skinned shape (D_k of u relative to x̂) with the example's free region
// as u and its anchors at rest: the rest solve must give back u, and skinning the offsets
// y = LBS + K(q)(u − x̂) (K from fit/unskinned_shape's L(rest)⁻¹, not the runtime's) the example at its
// free vertices and LBS elsewhere, to float32 accuracy.
namespace {
std::vector<Mat3> exact_gradients(const TorqueModel& m, const std::vector<Vec3>& u) {
  std::vector<Mat3> D(m.active_triangles.size());
  for (size_t k = 0; k < D.size(); ++k) {
    const Triangle& t = m.triangles[m.active_triangles[k]];
    Mat3 vinv;
    for (int c = 0; c < 9; ++c) vinv(c % 3, c / 3) = m.rest_frame_inverse[9 * k + c];
    D[k] = deformation_gradient(vinv, u[t[0]], u[t[1]], u[t[2]]);
  }
  return D;
}
}  // namespace

TEST(RestFormulation, ExactUnskinnedGradientsReproduceTheShapeTheyCameFrom) {
  const RestFit& f = rest_fit("makehuman_arm");
  const TorqueModel& m = f.model;
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(f.set);
  std::vector<uint8_t> is_free(m.welded_count(), 0);
  for (uint32_t v : m.free_vertices) is_free[v] = 1;
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  std::vector<Mat4> world, joint;
  for (size_t i = 0; i < f.set.examples.size(); i += 4) {
    const Example& e = f.set.examples[i];
    std::vector<Vec3> u = unskinned_shape(f.set, e, f.set.rest, rest_inverse), target(u.size());
    compute_world(f.set.skeleton, e.local, world);
    joint_matrices(f.set.rig, world, joint);
    double offset = 0.0;
    for (size_t v = 0; v < u.size(); ++v) {
      if (!is_free[v]) u[v] = f.set.rest[v];
      const Mat3 K = rest_offset_map(f.set.rig, joint.data(), f.set.weld.representative[v], rest_inverse[v]);
      target[v] = e.lbs[v] + K * (u[v] - f.set.rest[v]);
      offset = std::max(offset, (target[v] - e.lbs[v]).norm());
    }
    TorqueModel exact = m;
    constant_gradients(exact, exact_gradients(m, u));
    Evaluator ev(exact, f.set.rig, f.set.skeleton);
    ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
    double worst = 0.0;
    for (size_t v = 0; v < u.size(); ++v) worst = std::max(worst, (ev.welded_positions()[v] - target[v]).norm());
    EXPECT_GT(offset, 1e-4 * f.set.limb_length()) << e.file;  // the muscle moves the free region off LBS
    EXPECT_LT(worst, 1e-5 * f.set.limb_length()) << e.file;
  }
}

// The same on the examples as they are: what is left is the anchors' own LBS error, which the solve
// carries into the free region next to them (measured 8e-5 to 2.1e-3 of LBS's MSE).
TEST(RestFormulation, ExactUnskinnedGradientsReproduceTheExamples) {
  const RestFit& f = rest_fit("makehuman_arm");
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(f.set);
  std::vector<float> pos(3 * f.set.rig.vertex_count());
  for (size_t i = 0; i < f.set.examples.size(); i += 3) {
    const Example& e = f.set.examples[i];
    TorqueModel exact = f.model;
    constant_gradients(exact, exact_gradients(f.model, unskinned_shape(f.set, e, f.set.rest, rest_inverse)));
    Evaluator ev(exact, f.set.rig, f.set.skeleton);
    ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
    const double ratio = mean_squared(ev.welded_positions(), e.shape) / mean_squared(e.lbs, e.shape);
    EXPECT_LT(ratio, 5e-3) << e.file;
  }
}

// A rig whose skinning matrices are singular at the rest pose cannot skin rest-space offsets: the
// evaluator refuses it at construction, naming the glTF vertex (the lint's smoke evaluation reports
// that message under the extension's pointer).
TEST(RestFormulation, SingularRestSkinningIsRefused) {
  const RestFit& f = rest_fit("arm");
  MeshGeometry rig = f.set.rig;
  for (Mat4& ibm : rig.inverse_bind) ibm.topLeftCorner<3, 3>().setZero();
  try {
    Evaluator ev(f.model, rig, f.set.skeleton);
    FAIL() << "a singular rest skinning matrix was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("singular skinning matrix at the rest pose"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("glTF vertex"), std::string::npos) << e.what();
  }
}
