// End-to-end tests of the core pipeline on a generated arm: examples → fit → extension → evaluation.
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/method_comparison.h"
#include "extension/tsk_extension.h"
#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "model/cholesky_factor.h"
#include "io/asset_document.h"
#include <torqueskin/fitted_asset.h>
#include "synth/limb_samples.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tsk_pipeline_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// One generated arm shared by the tests (generation + loading take well under a second).
const std::string& arm_dir() {
  static const std::string dir = [] {
    const std::string d = temp_dir("arm");
    synth::write_limb_samples(synth::Limb::Arm, d, {});
    return d;
  }();
  return dir;
}

const ExampleSet& arm_set() {
  static const ExampleSet set = load_example_set(arm_dir() + "/manifest.json");
  return set;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write_fitted(const TorqueModel& model, const std::string& rig, const std::string& out) {
  AssetDocument doc = load_asset_document(rig);
  GltfBuilder b(doc.json, doc.bin, 0);
  write_tsk_extension(doc.json, b, model);
  b.finish();
  save_asset_document(std::move(doc), out);
  return out;
}

}  // namespace

TEST(Pipeline, SeamVerticesAreWelded) {
  const ExampleSet& set = arm_set();
  EXPECT_LT(set.weld.size(), set.rig.vertex_count());  // the UV seam duplicates vertices
  for (size_t v = 0; v < set.rig.vertex_count(); ++v) EXPECT_LT((set.rig.positions[v] - set.bind[set.weld.weld_map[v]]).norm(), 1e-9);
}

TEST(Pipeline, HeldOutErrorIsFarBelowLbs) {
  const ExampleSet& set = arm_set();
  const ExampleSet held = load_example_set(arm_dir() + "/heldout.json", false);
  std::vector<size_t> all(set.examples.size()), test(held.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  for (size_t i = 0; i < test.size(); ++i) test[i] = i;
  const auto methods = compare_methods(set, all, held, test, FitOptions{});
  ASSERT_EQ(methods.front().method, "torque model");
  ASSERT_EQ(methods.back().method, "LBS");
  const double ratio = methods.front().mean() / methods.back().mean();
  EXPECT_LT(ratio, 0.05) << "the issue's target: held-out MSE ≤ 0.05 × LBS";
  EXPECT_GT(methods.back().mean(), 0.0);
}

TEST(Pipeline, RestPoseAtMinimumTorqueReproducesRestShape) {
  const ExampleSet& set = arm_set();
  const TorqueModel model = fit_model(set, FitOptions{});
  Evaluator ev(model, set.rig, set.skeleton);
  std::vector<float> pos(3 * set.rig.vertex_count()), nrm(pos.size());
  ev.evaluate(set.skeleton.rest_local.data(), model.torque_min, pos.data(), nrm.data());
  double worst = 0;
  for (size_t v = 0; v < set.weld.size(); ++v) worst = std::max(worst, (ev.welded_positions()[v] - set.rest[v]).norm());
  EXPECT_LT(worst, 1e-2 * set.limb_length());  // measured 0.4% on this arm: the predictors are smooth fits, not interpolants
  for (size_t i = 0; i < nrm.size(); i += 3)
    EXPECT_NEAR(std::sqrt(nrm[i] * nrm[i] + nrm[i + 1] * nrm[i + 1] + nrm[i + 2] * nrm[i + 2]), 1.0, 1e-5);
}

TEST(Pipeline, IdentityRelativeGradientsGiveExactlyLbs) {
  // With E = I everywhere the LBS-relative model must rebuild the LBS surface: the predictors carry
  // only what LBS gets wrong.
  const ExampleSet& set = arm_set();
  TorqueModel model = fit_model(set, FitOptions{});
  const int F = model.feature_count();
  for (auto* P : {&model.predictor_min, &model.predictor_max}) {
    std::fill(P->begin(), P->end(), 0.f);
    for (size_t k = 0; k < model.active_triangles.size(); ++k)
      for (int r = 3; r < 6; ++r) (*P)[(9 * k + r) * F + F - 1] = 1.f;  // S = I through the bias
  }
  Evaluator ev(model, set.rig, set.skeleton);
  std::vector<float> pos(3 * set.rig.vertex_count());
  const Example& e = set.examples[17];
  ev.evaluate(e.local.data(), e.torque, pos.data(), nullptr);
  for (size_t v = 0; v < set.weld.size(); ++v)
    EXPECT_LT((ev.welded_positions()[v] - e.lbs[v]).norm(), 1e-5 * set.limb_length()) << "vertex " << v;
}

TEST(Pipeline, ExtensionRoundTripEvaluatesIdentically) {
  const ExampleSet& set = arm_set();
  const TorqueModel model = fit_model(set, FitOptions{});
  const std::string dir = temp_dir("roundtrip");
  for (const std::string name : {"fitted.glb", "fitted.gltf"}) {
    const std::string path = write_fitted(model, arm_dir() + "/rig.glb", dir + "/" + name);
    const FittedAsset asset = load_fitted_asset(path);
    const TorqueModel& back = asset.model;
    EXPECT_EQ(back.weld_map, model.weld_map);
    EXPECT_EQ(back.free_vertices, model.free_vertices);
    EXPECT_EQ(back.factor_values, model.factor_values);
    EXPECT_EQ(back.predictor_max, model.predictor_max);
    EXPECT_EQ(back.rotation_blend, model.rotation_blend);
    EXPECT_EQ(back.feature_nodes, model.feature_nodes);
    Evaluator a(model, set.rig, set.skeleton), b(back, asset.geometry, asset.skeleton);
    std::vector<float> pa(3 * set.rig.vertex_count()), pb(pa.size()), na(pa.size()), nb(pa.size());
    const Example& e = set.examples[12];
    a.evaluate(e.local.data(), 13.0, pa.data(), na.data());
    b.evaluate(e.local.data(), 13.0, pb.data(), nb.data());
    EXPECT_EQ(pa, pb) << name;
    EXPECT_EQ(na, nb) << name;
  }
}

TEST(Pipeline, FitIsDeterministicAndKeepsTheRig) {
  const ExampleSet& set = arm_set();
  const std::string dir = temp_dir("determinism");
  const std::string rig_before = read_bytes(arm_dir() + "/rig.glb");
  FitOptions two_threads;
  two_threads.threads = 2;
  FitOptions one_thread;
  one_thread.threads = 1;
  write_fitted(fit_model(set, two_threads), arm_dir() + "/rig.glb", dir + "/a.glb");
  write_fitted(fit_model(set, one_thread), arm_dir() + "/rig.glb", dir + "/b.glb");
  EXPECT_EQ(read_bytes(dir + "/a.glb"), read_bytes(dir + "/b.glb"));
  EXPECT_EQ(read_bytes(arm_dir() + "/rig.glb"), rig_before);
  // The rest of the asset is kept: every original accessor and node is still there, unchanged.
  tinygltf::Model rig, out;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&rig, &err, &warn, arm_dir() + "/rig.glb"));
  ASSERT_TRUE(loader.LoadBinaryFromFile(&out, &err, &warn, dir + "/a.glb"));
  ASSERT_EQ(rig.nodes.size(), out.nodes.size());
  ASSERT_GT(out.accessors.size(), rig.accessors.size());
  for (size_t i = 0; i < rig.accessors.size(); ++i) {
    const auto& ra = rig.accessors[i];
    const auto& oa = out.accessors[i];
    ASSERT_EQ(ra.count, oa.count);
    const auto& rv = rig.bufferViews[ra.bufferView];
    const auto& ov = out.bufferViews[oa.bufferView];
    ASSERT_EQ(rv.byteLength, ov.byteLength);
    EXPECT_EQ(0, std::memcmp(rig.buffers[0].data.data() + rv.byteOffset, out.buffers[0].data.data() + ov.byteOffset, rv.byteLength))
        << "accessor " << i;
  }
  EXPECT_EQ(out.extensionsUsed, std::vector<std::string>{"TSK_torque_skinning"});
  EXPECT_TRUE(out.extensionsRequired.empty());
}

TEST(Pipeline, Float32FactorMatchesDoublePrecisionSolve) {
  const ExampleSet& set = arm_set();
  FitReport report;
  FitDiagnostics diagnostics;
  const TorqueModel model = fit_model(set, FitOptions{}, FitVariant{}, &report, &diagnostics);
  const CholeskyFactor<double>& f64 = diagnostics.factor64;
  const CholeskyFactor<float> f32 = stored_factor(model);
  // Right-hand sides from the example shapes themselves: the solve must land on real positions.
  const size_t n = model.free_count();
  std::vector<double> b(3 * n), b32, scratch(3 * n);
  for (size_t f = 0; f < n; ++f)
    for (int c = 0; c < 3; ++c) b[3 * f + c] = set.examples[9].shape[model.free_vertices[f]][c] * (1.0 + 0.1 * c);
  b32 = b;
  solve_with_factor(f64, b.data(), scratch.data());
  solve_with_factor(f32, b32.data(), scratch.data());
  double worst = 0, scale = 0;
  for (size_t i = 0; i < b.size(); ++i) {
    worst = std::max(worst, std::abs(b[i] - b32[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  EXPECT_LT(worst / scale, 1e-4);
  std::printf("float32 factor: max |x32 - x64| / max |x64| = %.3g over %zu free vertices\n", worst / scale, n);
}

TEST(Pipeline, PaperFormulationFitsAndRoundTrips) {
  const ExampleSet& set = arm_set();
  FitOptions opt;
  opt.formulation = Formulation::Paper;
  const TorqueModel model = fit_model(set, opt);
  EXPECT_EQ(model.triangle_frame.size(), model.active_triangles.size());
  const std::string path = write_fitted(model, arm_dir() + "/rig.glb", temp_dir("paper") + "/paper.glb");
  const FittedAsset asset = load_fitted_asset(path);
  EXPECT_EQ(asset.model.formulation, Formulation::Paper);
  EXPECT_EQ(asset.model.frame_nodes, model.frame_nodes);
}
