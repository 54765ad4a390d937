// The GLSL runtime (runtime_glsl/) against the CPU reference (runtime/evaluator.cpp): for each shipped
// sample, fitted here, at random (pose, torque) pairs inside the trained range, the Vulkan (lavapipe)
// and OpenGL (llvmpipe via EGL) results must match: max vertex deviation ≤ 1e-4 × bounding-box
// diagonal, normals within 0.1°. And a corrupted blob must be caught by the same check, so a broken
// shader or packer cannot pass.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <unistd.h>

#include "fit/example_set.h"
#include "model/rotation.h"
#include "model/pose_features.h"
#include <torqueskin/fitted_asset.h>

#ifdef TSK_HAVE_GPU
#include "gpu_evaluator.h"

namespace tsk {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxRelativeDeviation = 1e-4;
constexpr double kMaxNormalDegrees = 0.1;
constexpr int kPairs = 20;

struct Sample {
  FittedAsset asset;
  // Per feature joint, per component: the range of θ̃ over the examples.
  std::vector<Vec3> lo, hi;
};

int run(const std::string& command) { return std::system(command.c_str()); }

// samples/<limb>/manifest.json when shipped, else generated into the scratch dir; fitted there once.
// "<limb>_paper" fits the paper formulation (absolute gradients in joint frames) instead of the default,
// "<limb>_rest" the rest formulation (solved in rest space, offsets skinned), "<limb>_restlin" the
// rest-linear one (the same, with D = [r]× + S).
const Sample& sample(const std::string& key) {
  static std::map<std::string, std::unique_ptr<Sample>> cache;
  auto& slot = cache[key];
  auto ends_with = [&key](const std::string& tail) {
    return key.size() > tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0;
  };
  const std::string formulation = ends_with("_paper") ? "paper" : ends_with("_rest") ? "rest" : ends_with("_restlin") ? "rest-linear" : "";
  const std::string suffix = formulation == "rest-linear" ? "restlin" : formulation;
  const std::string name = formulation.empty() ? key : key.substr(0, key.size() - suffix.size() - 1);
  if (slot) return *slot;
  const fs::path scratch = fs::path(TSK_SCRATCH_DIR);
  fs::create_directories(scratch);
  fs::path manifest = fs::path(TSK_SOURCE_DIR) / "samples" / name / "manifest.json";
  if (!fs::exists(manifest)) {
    manifest = scratch / name / "manifest.json";
    if (!fs::exists(manifest)) {
      EXPECT_EQ(run(std::string(TSK_CLI) + " --quiet synth " + name + " -o " + (scratch / name).string()), 0);
    }
  }
  const fs::path fitted = scratch / (key + "_fitted.glb");
  // Refit when the CLI is newer than the fitted file: the asset format may have moved on.
  if (!fs::exists(fitted) || fs::last_write_time(fitted) < fs::last_write_time(manifest) ||
      fs::last_write_time(fitted) < fs::last_write_time(fs::path(TSK_CLI))) {
    // Fitted under a private name, then renamed: test processes running in parallel never see half a file.
    const fs::path tmp = scratch / (key + "_" + std::to_string(::getpid()) + ".glb");
    EXPECT_EQ(run(std::string(TSK_CLI) + " --quiet fit " + manifest.string() + " -o " + tmp.string() +
                  (formulation.empty() ? "" : " --formulation " + formulation)),
              0);
    fs::rename(tmp, fitted);
  }
  // Built aside and cached only when complete, so a failed load fails every test that needs it.
  auto s = std::make_unique<Sample>();
  s->asset = load_fitted_asset(fitted.string());
  const ExampleSet set = load_example_set(manifest.string());
  const TorqueModel& m = s->asset.model;
  s->lo.assign(m.feature_nodes.size(), Vec3::Constant(1e9));
  s->hi.assign(m.feature_nodes.size(), Vec3::Constant(-1e9));
  for (const Example& e : set.examples)
    for (size_t j = 0; j < m.feature_nodes.size(); ++j) {
      const Vec3 t = relative_rotation(e.local[m.feature_nodes[j]], m.feature_rest_rotation[j]);
      s->lo[j] = s->lo[j].cwiseMin(t);
      s->hi[j] = s->hi[j].cwiseMax(t);
    }
  slot = std::move(s);
  return *slot;
}

// A pose with every feature joint at a uniformly random θ̃ inside the examples' range, and a torque.
std::vector<Mat4> random_pose(const Sample& s, std::mt19937& rng) {
  std::vector<Mat4> local = s.asset.skeleton.rest_local;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const TorqueModel& m = s.asset.model;
  for (size_t j = 0; j < m.feature_nodes.size(); ++j) {
    Vec3 t;
    for (int c = 0; c < 3; ++c) t[c] = s.lo[j][c] + u(rng) * (s.hi[j][c] - s.lo[j][c]);
    local[m.feature_nodes[j]].block<3, 3>(0, 0) = rotation_exp(t) * m.feature_rest_rotation[j].toRotationMatrix();
  }
  return local;
}

struct Deviation {
  double position = 0.0;  // max |Δp| / bbox diagonal
  double normal_deg = 0.0;
};

Deviation compare(const std::vector<float>& p_ref, const std::vector<float>& n_ref, const std::vector<float>& p,
                  const std::vector<float>& n) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (size_t v = 0; v < p_ref.size() / 3; ++v) {
    const Vec3 q(p_ref[3 * v], p_ref[3 * v + 1], p_ref[3 * v + 2]);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double diag = (hi - lo).norm();
  Deviation d;
  for (size_t v = 0; v < p_ref.size() / 3; ++v) {
    const Vec3 a(p_ref[3 * v], p_ref[3 * v + 1], p_ref[3 * v + 2]), b(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
    const Vec3 na(n_ref[3 * v], n_ref[3 * v + 1], n_ref[3 * v + 2]), nb(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
    const double dp = (a - b).norm() / diag;
    const double angle = std::atan2(na.cross(nb).norm(), na.dot(nb)) * 180.0 / M_PI;
    d.position = std::isfinite(dp) ? std::max(d.position, dp) : 1e300;
    d.normal_deg = std::isfinite(angle) ? std::max(d.normal_deg, angle) : 1e300;
  }
  return d;
}

// nullptr (the test skips) only when the machine has no such device or context; any other failure
// (packing, shader compilation, pipeline creation) propagates and fails the test.
std::unique_ptr<GpuEvaluator> make_gpu(GpuBackend b, const FittedAsset& a, const GpuBlob* blob = nullptr,
                                       uint32_t narrow_level = gpu::kNarrowLevel) {
  const GpuBlob packed = blob ? *blob : pack_gpu_blob(a.model, a.geometry, a.skeleton);
  try {
    return std::make_unique<GpuEvaluator>(b, a.model, a.geometry, a.skeleton, packed, narrow_level);
  } catch (const Error& e) {
    const std::string what = e.what();
    const bool no_device =
        what.rfind("Vulkan: vkCreateInstance", 0) == 0 || what.rfind("Vulkan: no physical device", 0) == 0 || what.rfind("EGL:", 0) == 0;
    if (!no_device) throw;
    std::printf("[ note     ] %s backend unavailable: %s\n", gpu_backend_name(b), e.what());
    return nullptr;
  }
}

// Worst deviation of the GPU from the CPU over kPairs random (pose, torque) pairs (fixed seed).
Deviation worst_over_pairs(const Sample& s, GpuEvaluator& gpu, unsigned seed) {
  const FittedAsset& a = s.asset;
  Evaluator cpu(a.model, a.geometry, a.skeleton);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const size_t n = 3 * a.geometry.vertex_count();
  std::vector<float> p_ref(n), n_ref(n), p(n), nn(n);
  Deviation worst;
  for (int i = 0; i < kPairs; ++i) {
    const std::vector<Mat4> local = random_pose(s, rng);
    const double torque = a.model.torque_min + u(rng) * (a.model.torque_max - a.model.torque_min);
    cpu.evaluate(local.data(), torque, p_ref.data(), n_ref.data());
    gpu.evaluate(local.data(), torque, p.data(), nn.data());
    const Deviation d = compare(p_ref, n_ref, p, nn);
    worst.position = std::max(worst.position, d.position);
    worst.normal_deg = std::max(worst.normal_deg, d.normal_deg);
  }
  return worst;
}

class GpuParity : public ::testing::TestWithParam<std::tuple<std::string, GpuBackend>> {};

TEST_P(GpuParity, MatchesCpuReferenceAtRandomPosesAndTorques) {
  const auto& [name, backend] = GetParam();
  const Sample& s = sample(name);
  auto gpu = make_gpu(backend, s.asset);
  if (!gpu) GTEST_SKIP() << "no " << gpu_backend_name(backend) << " device";
  const Deviation d = worst_over_pairs(s, *gpu, 1234);
  std::printf(
      "[ parity   ] %s %s (%s): %zu vertices, %zu free, %u+%u levels: max deviation %.3g x bbox diagonal, max normal angle %.3g deg\n",
      name.c_str(), gpu_backend_name(backend), gpu->device_name().c_str(), s.asset.geometry.vertex_count(), s.asset.model.free_count(),
      gpu->blob().header(gpu::kHdrForwardLevels), gpu->blob().header(gpu::kHdrBackwardLevels), d.position, d.normal_deg);
  RecordProperty("max_relative_deviation", std::to_string(d.position));
  RecordProperty("max_normal_degrees", std::to_string(d.normal_deg));
  EXPECT_LE(d.position, kMaxRelativeDeviation);
  EXPECT_LE(d.normal_deg, kMaxNormalDegrees);
}

// The samples' levels are all narrow, so the default chains them; the same solve with one dispatch per
// level (the path wide levels take) must agree as well.
class GpuParityPerLevel : public ::testing::TestWithParam<GpuBackend> {};

TEST_P(GpuParityPerLevel, OneDispatchPerLevelMatchesToo) {
  const Sample& s = sample("leg");
  auto gpu = make_gpu(GetParam(), s.asset, nullptr, 0);
  if (!gpu) GTEST_SKIP() << "no device";
  const uint32_t levels = gpu->blob().header(gpu::kHdrForwardLevels) + gpu->blob().header(gpu::kHdrBackwardLevels);
  EXPECT_EQ(gpu->dispatches_per_frame(), 4u + levels + 1u);
  const Deviation d = worst_over_pairs(s, *gpu, 77);
  std::printf("[ parity   ] leg %s, one dispatch per level (%zu dispatches): max deviation %.3g x bbox diagonal, %.3g deg\n",
              gpu_backend_name(GetParam()), gpu->dispatches_per_frame(), d.position, d.normal_deg);
  EXPECT_LE(d.position, kMaxRelativeDeviation);
  EXPECT_LE(d.normal_deg, kMaxNormalDegrees);
}

INSTANTIATE_TEST_SUITE_P(Backends, GpuParityPerLevel, ::testing::Values(GpuBackend::Vulkan, GpuBackend::GL),
                         [](const auto& info) { return std::string(gpu_backend_name(info.param)); });

INSTANTIATE_TEST_SUITE_P(Samples, GpuParity,
                         ::testing::Combine(::testing::Values(std::string("arm"), std::string("leg"), std::string("arm_paper"),
                                                              std::string("arm_rest"), std::string("makehuman_arm_rest"),
                                                              std::string("arm_restlin"), std::string("makehuman_arm_restlin")),
                                            ::testing::Values(GpuBackend::Vulkan, GpuBackend::GL)),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + gpu_backend_name(std::get<1>(info.param)); });

// The parity check must fail when the data the shaders read is wrong: one predictor coefficient (the
// bias of a rotation row at maximum torque), or one off-diagonal value of the factor.
class GpuPerturbation : public ::testing::TestWithParam<GpuBackend> {};

TEST_P(GpuPerturbation, CorruptedBlobIsCaught) {
  const Sample& s = sample("arm");
  const TorqueModel& m = s.asset.model;
  ASSERT_GT(m.free_count(), 0u);
  const GpuBlob clean = pack_gpu_blob(m, s.asset.geometry, s.asset.skeleton);
  {
    GpuBlob bad = clean;
    const uint32_t F = static_cast<uint32_t>(m.feature_count()), k = static_cast<uint32_t>(m.active_triangles.size() / 2);
    uint32_t& w = bad.words[bad.section(gpu::kSecPredictorMax) + (9 * k + 0) * F + (F - 1)];
    float v;
    std::memcpy(&v, &w, 4);
    v += 0.2f;  // 0.2 rad about x for one triangle
    std::memcpy(&w, &v, 4);
    auto gpu = make_gpu(GetParam(), s.asset, &bad);
    if (!gpu) GTEST_SKIP() << "no device";
    const Deviation d = worst_over_pairs(s, *gpu, 99);
    std::printf("[ perturb  ] predictor coefficient: max deviation %.3g x bbox diagonal, %.3g deg\n", d.position, d.normal_deg);
    EXPECT_TRUE(d.position > kMaxRelativeDeviation || d.normal_deg > kMaxNormalDegrees) << "a perturbed predictor went unnoticed";
  }
  {
    GpuBlob bad = clean;
    ASSERT_GT(bad.header(gpu::kHdrFactorOffDiagonal), 0u);
    const uint32_t e = bad.header(gpu::kHdrFactorOffDiagonal) / 2;
    uint32_t& w = bad.words[bad.section(gpu::kSecForward) + 2 * e + 1];
    float v;
    std::memcpy(&v, &w, 4);
    v *= 1.2f;  // 20% on one factor entry
    std::memcpy(&w, &v, 4);
    auto gpu = make_gpu(GetParam(), s.asset, &bad);
    if (!gpu) GTEST_SKIP() << "no device";
    const Deviation d = worst_over_pairs(s, *gpu, 99);
    std::printf("[ perturb  ] factor entry: max deviation %.3g x bbox diagonal, %.3g deg\n", d.position, d.normal_deg);
    EXPECT_TRUE(d.position > kMaxRelativeDeviation || d.normal_deg > kMaxNormalDegrees) << "a perturbed factor went unnoticed";
  }
  {
    // The rest formulation's L(rest)⁻¹ of one free vertex, 10% off: its skinned offset moves.
    const Sample& r = sample("arm_rest");
    GpuBlob bad = pack_gpu_blob(r.asset.model, r.asset.geometry, r.asset.skeleton);
    ASSERT_EQ(bad.section_words(gpu::kSecRestSkinInverse), 12 * bad.header(gpu::kHdrFree));
    for (uint32_t i = 0; i < bad.header(gpu::kHdrFree); ++i) {  // every free vertex: one may barely move
      uint32_t& w = bad.words[bad.section(gpu::kSecRestSkinInverse) + 12 * i];
      float v;
      std::memcpy(&v, &w, 4);
      v *= 1.1f;
      std::memcpy(&w, &v, 4);
    }
    auto gpu = make_gpu(GetParam(), r.asset, &bad);
    if (!gpu) GTEST_SKIP() << "no device";
    const Deviation d = worst_over_pairs(r, *gpu, 99);
    std::printf("[ perturb  ] rest skinning inverses: max deviation %.3g x bbox diagonal, %.3g deg\n", d.position, d.normal_deg);
    EXPECT_TRUE(d.position > kMaxRelativeDeviation || d.normal_deg > kMaxNormalDegrees) << "perturbed L(rest)⁻¹ went unnoticed";
  }
  {
    // And the clean blob through the same path passes (the check itself is not trivially failing).
    auto gpu = make_gpu(GetParam(), s.asset, &clean);
    ASSERT_TRUE(gpu);
    const Deviation d = worst_over_pairs(s, *gpu, 99);
    EXPECT_LE(d.position, kMaxRelativeDeviation);
    EXPECT_LE(d.normal_deg, kMaxNormalDegrees);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, GpuPerturbation, ::testing::Values(GpuBackend::Vulkan, GpuBackend::GL),
                         [](const auto& info) { return std::string(gpu_backend_name(info.param)); });

// The packed layout itself: header, alignment, and the solve's level sets cover every row once.
TEST(GpuBlob, LayoutIsConsistent) {
  const Sample& s = sample("leg");
  const GpuBlob b = pack_gpu_blob(s.asset.model, s.asset.geometry, s.asset.skeleton);
  EXPECT_EQ(b.header(gpu::kHdrMagic), gpu::kMagic);
  EXPECT_EQ(b.header(gpu::kHdrTotalWords), b.words.size());
  for (uint32_t sec = 0; sec < gpu::kSectionCount; ++sec) {
    EXPECT_EQ(b.section(static_cast<gpu::Section>(sec)) % 4, 0u) << "section " << sec << " is not 16-byte aligned";
    EXPECT_LE(b.section(static_cast<gpu::Section>(sec)), b.words[gpu::kHdrSection + sec + 1]);
  }
  const uint32_t nf = b.header(gpu::kHdrFree);
  for (auto [ptr, rows, levels] : {std::tuple{gpu::kSecForwardLevelPtr, gpu::kSecForwardLevelRows, gpu::kHdrForwardLevels},
                                   std::tuple{gpu::kSecBackwardLevelPtr, gpu::kSecBackwardLevelRows, gpu::kHdrBackwardLevels}}) {
    const uint32_t L = b.header(levels);
    EXPECT_EQ(b.words[b.section(ptr) + L], nf);
    std::vector<int> seen(nf, 0);
    for (uint32_t i = 0; i < nf; ++i) ++seen[b.words[b.section(rows) + i]];
    for (uint32_t i = 0; i < nf; ++i) EXPECT_EQ(seen[i], 1);
  }
  // The formulation word and the rest formulation's own section (empty for the others).
  EXPECT_EQ(b.header(gpu::kHdrFormulation), 0u);
  EXPECT_EQ(b.section_words(gpu::kSecRestSkinInverse), 0u);
  const Sample& r = sample("arm_rest");
  const GpuBlob rb = pack_gpu_blob(r.asset.model, r.asset.geometry, r.asset.skeleton);
  EXPECT_EQ(rb.header(gpu::kHdrFormulation), 2u);
  EXPECT_EQ(rb.section_words(gpu::kSecRestSkinInverse), 12 * rb.header(gpu::kHdrFree));
}

// The packer refuses a rest model whose rig is singular at the rest pose (no L(rest)⁻¹ to store).
TEST(GpuBlob, RestFormulationNeedsInvertibleRestSkinning) {
  const Sample& r = sample("arm_rest");
  MeshGeometry rig = r.asset.geometry;
  for (Mat4& ibm : rig.inverse_bind) ibm.topLeftCorner<3, 3>().setZero();
  EXPECT_THROW(pack_gpu_blob(r.asset.model, rig, r.asset.skeleton), Error);
}

// A mesh another tool rewrote after the fit (same vertex count) is refused as the loader refuses it:
// an engine packs with the mesh it loaded itself, not through load_fitted_asset.
TEST(GpuBlob, StaleMeshIsRefused) {
  const Sample& s = sample("arm");
  MeshGeometry swapped = s.asset.geometry;  // two vertices' positions exchanged (a reorder)
  std::swap(swapped.positions[0], swapped.positions[swapped.positions.size() / 2]);
  try {
    pack_gpu_blob(s.asset.model, swapped, s.asset.skeleton);
    ADD_FAILURE() << "a reordered mesh was packed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("TSK_"), std::string::npos) << e.what();
  }
  MeshGeometry moved = s.asset.geometry;  // one vertex moved by 1% of the mesh
  moved.positions[7] += Vec3(0.01, 0.0, 0.0);
  EXPECT_THROW(pack_gpu_blob(s.asset.model, moved, s.asset.skeleton), Error);
  EXPECT_NO_THROW(pack_gpu_blob(s.asset.model, s.asset.geometry, s.asset.skeleton));
}

}  // namespace
}  // namespace tsk

#else
TEST(GpuParity, SkippedWithoutGlslRuntime) { GTEST_SKIP() << "built without the GLSL runtime (TSK_BUILD_GLSL=OFF)"; }
#endif
