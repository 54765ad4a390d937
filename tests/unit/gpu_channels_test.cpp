// The GLSL runtime with several torque channels (blob version 5) against the CPU reference. The model:
// makehuman_arm fitted rest-linear (one channel), turned into K channels on overlapping bands of the
// arm (base A = its minimum-torque predictor, channel k's delta a scaled copy of B = P_max − P_min on
// its band, each channel its own range and blend polynomials, each on its own skin joint). A fit of
// K channels would give the same kind of data; building it here keeps the test to the runtime and
// fast. Positions within 1e-4 × bbox diagonal and normals within 0.1° (as gpu_parity_test), for
// K = 1 in the channel form and K = 4, at each channel alone at its maximum, all at the maximum and
// mixed torques; and the check must fail when one channel's deltas in the blob are zeroed.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <unistd.h>

#include "model/rotation.h"

#ifdef TSK_HAVE_GPU
#include "gpu_evaluator.h"

namespace tsk {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxRelativeDeviation = 1e-4;
constexpr double kMaxNormalDegrees = 0.1;

// makehuman_arm fitted rest-linear, once per scratch dir (the same file gpu_parity_test fits).
const FittedAsset& base_asset() {
  static std::unique_ptr<FittedAsset> cached;
  if (cached) return *cached;
  const fs::path scratch = fs::path(TSK_SCRATCH_DIR);
  fs::create_directories(scratch);
  const fs::path manifest = fs::path(TSK_SOURCE_DIR) / "samples" / "makehuman_arm" / "manifest.json";
  const fs::path fitted = scratch / "makehuman_arm_restlin_fitted.glb";
  if (!fs::exists(fitted) || fs::last_write_time(fitted) < fs::last_write_time(fs::path(TSK_CLI))) {
    const fs::path tmp = scratch / ("channels_" + std::to_string(::getpid()) + ".glb");
    EXPECT_EQ(
        std::system(
            (std::string(TSK_CLI) + " --quiet fit " + manifest.string() + " -o " + tmp.string() + " --formulation rest-linear").c_str()),
        0);
    fs::rename(tmp, fitted);
  }
  cached = std::make_unique<FittedAsset>(load_fitted_asset(fitted.string()));
  return *cached;
}

// K channels on overlapping bands along the free region's longest axis (band k covers [k, k + 2) fifths when
// K = 4; K = 1: every active triangle with B itself, the model's own range and blends).
TorqueModel several_channels(const TorqueModel& one, const MeshGeometry& rig, int K) {
  TorqueModel m = one;
  const size_t na = m.active_triangles.size(), F = static_cast<size_t>(m.feature_count());
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (uint32_t t : m.active_triangles)  // the bands span the free region, not the whole mesh
    for (uint32_t v : m.triangles[t]) {
      const Vec3 p(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const double scale[4] = {1.0, 0.7, 1.3, 0.5};
  const double range[4][2] = {{m.torque_min, m.torque_max}, {-10.0, 10.0}, {0.0, 20.0}, {5.0, 60.0}};
  const std::vector<double> rblend[4] = {one.rotation_blend, {0.0, 1.0}, {0.0, 0.0, 1.0}, {0.0, 1.5, -0.5}};
  const std::vector<double> sblend[4] = {one.scale_blend, {0.0, 0.0, 1.0}, {0.0, 1.0}, {0.2, 0.8}};
  m.channels.assign(K, TorqueChannel{});
  for (int k = 0; k < K; ++k) {
    TorqueChannel& c = m.channels[k];
    c.node = rig.joints[static_cast<size_t>(k) % rig.joints.size()];
    c.min = range[k][0];
    c.max = range[k][1];
    c.rotation_blend = rblend[k];
    c.scale_blend = sblend[k];
    for (size_t t = 0; t < na; ++t) {
      const Triangle& tri = m.triangles[m.active_triangles[t]];
      double u = 0.0;
      for (uint32_t v : tri) u += (m.rest_positions[3 * v + axis] - lo[axis]) / (3.0 * (hi[axis] - lo[axis]));
      if (K > 1 && (u < 0.2 * k || u >= 0.2 * (k + 2))) continue;
      c.triangles.push_back(static_cast<uint32_t>(t));
      for (size_t i = 0; i < 9 * F; ++i)
        c.predictor_delta.push_back(static_cast<float>(scale[k] * (one.predictor_max[9 * F * t + i] - one.predictor_min[9 * F * t + i])));
    }
  }
  m.predictor_max.clear();
  m.torque_node = m.channels[0].node;
  m.torque_min = m.channels[0].min;
  m.torque_max = m.channels[0].max;
  return m;
}

struct Deviation {
  double position = 0.0, normal_deg = 0.0;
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

std::unique_ptr<GpuEvaluator> make_gpu(GpuBackend b, const TorqueModel& m, const FittedAsset& a, const GpuBlob& blob) {
  try {
    return std::make_unique<GpuEvaluator>(b, m, a.geometry, a.skeleton, blob);
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind("Vulkan: vkCreateInstance", 0) == 0 || what.rfind("Vulkan: no physical device", 0) == 0 || what.rfind("EGL:", 0) == 0) {
      std::printf("[ note     ] %s backend unavailable: %s\n", gpu_backend_name(b), e.what());
      return nullptr;
    }
    throw;
  }
}

// The torque combinations: all at minimum, each channel alone at its maximum, all at maximum, and
// random mixes (fixed seed), one torque per channel.
std::vector<std::vector<double>> combinations(const TorqueModel& m) {
  const size_t K = m.channels.size();
  std::vector<std::vector<double>> out;
  std::vector<double> lo(K), hi(K);
  for (size_t k = 0; k < K; ++k) {
    lo[k] = m.channels[k].min;
    hi[k] = m.channels[k].max;
  }
  out.push_back(lo);
  for (size_t k = 0; k < K; ++k) {
    out.push_back(lo);
    out.back()[k] = hi[k];
  }
  out.push_back(hi);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 4; ++i) {
    out.push_back(lo);
    for (size_t k = 0; k < K; ++k) out.back()[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
  }
  return out;
}

// Poses: the rest pose and the feature joints bent by fixed rotations (deterministic).
std::vector<std::vector<Mat4>> poses(const FittedAsset& a) {
  std::vector<std::vector<Mat4>> out(1, a.skeleton.rest_local);
  for (double s : {0.4, -0.3}) {
    std::vector<Mat4> local = a.skeleton.rest_local;
    for (size_t j = 0; j < a.model.feature_nodes.size(); ++j)
      local[a.model.feature_nodes[j]].block<3, 3>(0, 0) =
          rotation_exp(Vec3(s, 0.5 * s, -0.3 * s)) * a.model.feature_rest_rotation[j].toRotationMatrix();
    out.push_back(local);
  }
  return out;
}

// Worst GPU-vs-CPU deviation over every pose and combination; `moved` the largest CPU displacement a
// channel's torque causes relative to all at minimum (× bbox diagonal), so the test shows the channels act.
Deviation worst(const TorqueModel& m, const FittedAsset& a, GpuEvaluator& gpu, double* moved = nullptr) {
  Evaluator cpu(m, a.geometry, a.skeleton);
  const size_t n = 3 * a.geometry.vertex_count();
  std::vector<float> p_ref(n), n_ref(n), p(n), nn(n), p_min(n);
  Deviation w;
  if (moved) *moved = 0.0;
  for (const std::vector<Mat4>& local : poses(a)) {
    bool first = true;
    for (const std::vector<double>& t : combinations(m)) {
      cpu.evaluate(local.data(), t.data(), t.size(), p_ref.data(), n_ref.data());
      gpu.evaluate(local.data(), t.data(), t.size(), p.data(), nn.data());
      const Deviation d = compare(p_ref, n_ref, p, nn);
      w.position = std::max(w.position, d.position);
      w.normal_deg = std::max(w.normal_deg, d.normal_deg);
      if (first) p_min = p_ref;
      if (moved && !first) *moved = std::max(*moved, compare(p_min, n_ref, p_ref, n_ref).position);
      first = false;
    }
  }
  return w;
}

class GpuChannels : public ::testing::TestWithParam<std::tuple<int, GpuBackend>> {};

TEST_P(GpuChannels, MatchesCpuReferenceAtEachChannelAllAndMixedTorques) {
  const auto& [K, backend] = GetParam();
  const FittedAsset& a = base_asset();
  const TorqueModel m = several_channels(a.model, a.geometry, K);
  const GpuBlob blob = pack_gpu_blob(m, a.geometry, a.skeleton);
  auto gpu = make_gpu(backend, m, a, blob);
  if (!gpu) GTEST_SKIP() << "no " << gpu_backend_name(backend) << " device";
  double moved = 0.0;
  const Deviation d = worst(m, a, *gpu, &moved);
  size_t entries = 0;
  for (const TorqueChannel& c : m.channels) {
    EXPECT_GT(c.triangles.size(), 0u);
    entries += c.triangles.size();
  }
  std::printf(
      "[ channels ] K=%d %s (%s): %zu (triangle, channel) entries over %zu active triangles; torques move the CPU result up to "
      "%.3g x bbox diagonal; GPU max deviation %.3g, max normal angle %.3g deg\n",
      K, gpu_backend_name(backend), gpu->device_name().c_str(), entries, m.active_triangles.size(), moved, d.position, d.normal_deg);
  EXPECT_GT(moved, 10 * kMaxRelativeDeviation) << "the channels must visibly move the surface for the parity to mean anything";
  EXPECT_LE(d.position, kMaxRelativeDeviation);
  EXPECT_LE(d.normal_deg, kMaxNormalDegrees);
}

INSTANTIATE_TEST_SUITE_P(Backends, GpuChannels,
                         ::testing::Combine(::testing::Values(1, 4), ::testing::Values(GpuBackend::Vulkan, GpuBackend::GL)),
                         [](const auto& info) {
                           return "K" + std::to_string(std::get<0>(info.param)) + "_" + gpu_backend_name(std::get<1>(info.param));
                         });

// Zeroing one channel's deltas in the blob must break the parity (the shader reads them).
TEST(GpuChannelsPerturbation, ZeroedChannelDeltasAreCaught) {
  const FittedAsset& a = base_asset();
  const TorqueModel m = several_channels(a.model, a.geometry, 4);
  GpuBlob blob = pack_gpu_blob(m, a.geometry, a.skeleton);
  const uint32_t F = static_cast<uint32_t>(m.feature_count());
  const uint32_t first = blob.words[gpu::kHdrChannelSection + gpu::kSecChannelDelta] +
                         9 * F * static_cast<uint32_t>(m.channels[0].triangles.size() + m.channels[1].triangles.size());
  std::fill(blob.words.begin() + first, blob.words.begin() + first + 9 * F * m.channels[2].triangles.size(), 0u);
  auto gpu = make_gpu(GpuBackend::Vulkan, m, a, blob);
  if (!gpu) GTEST_SKIP() << "no device";
  EXPECT_GT(worst(m, a, *gpu).position, kMaxRelativeDeviation);
}

// One-channel models keep blob version 4 with the channel words zero; K channels: version 5, the
// channel table inside the blob, aligned, and the frame one vec4 per channel.
TEST(GpuChannelsBlob, VersionsAndChannelTable) {
  const FittedAsset& a = base_asset();
  const GpuBlob one = pack_gpu_blob(a.model, a.geometry, a.skeleton);
  EXPECT_EQ(one.header(gpu::kHdrVersion), gpu::kVersion);
  for (uint32_t w = gpu::kHdrChannels; w < gpu::kHeaderWords; ++w) EXPECT_EQ(one.words[w], 0u) << w;
  EXPECT_EQ(one.frame_bytes(), 16ull * (1 + 3 * a.geometry.joints.size() + a.model.feature_nodes.size()));
  const TorqueModel m = several_channels(a.model, a.geometry, 4);
  const GpuBlob b = pack_gpu_blob(m, a.geometry, a.skeleton);
  EXPECT_EQ(b.header(gpu::kHdrVersion), gpu::kVersionChannels);
  EXPECT_EQ(b.words[gpu::kHdrChannels], 4u);
  EXPECT_EQ(b.frame_bytes(), one.frame_bytes() + 16ull * 3);
  // The version-4 part is the one-channel layout (same sections, same offsets) up to the predictors.
  for (uint32_t s = 0; s <= gpu::kSecPredictorMax; ++s)
    EXPECT_EQ(b.section(static_cast<gpu::Section>(s)), one.section(static_cast<gpu::Section>(s)));
  EXPECT_EQ(b.section_words(gpu::kSecPredictorMax), 0u);
  size_t entries = 0;
  for (const TorqueChannel& c : m.channels) entries += c.triangles.size();
  const uint32_t* cs = b.words.data() + gpu::kHdrChannelSection;
  for (uint32_t s = 0; s < gpu::kChannelSectionCount; ++s) {
    EXPECT_EQ(cs[s] % 4, 0u);
    EXPECT_LE(cs[s], cs[s + 1]);
  }
  EXPECT_EQ(cs[gpu::kChannelSectionCount], b.header(gpu::kHdrTotalWords));
  EXPECT_EQ(b.words[cs[gpu::kSecTriangleChannelOffset] + m.active_triangles.size()], entries);
  EXPECT_GE(cs[gpu::kSecChannelDelta + 1] - cs[gpu::kSecChannelDelta], 9ull * m.feature_count() * entries);
  // The one-torque call refuses a several-channel model, as the CPU's does; a wrong count too.
  auto gpu = make_gpu(GpuBackend::Vulkan, m, a, b);
  if (!gpu) GTEST_SKIP() << "no device";
  std::vector<float> p(3 * a.geometry.vertex_count()), n(p.size());
  const double t[4] = {0, 0, 0, 0};
  EXPECT_THROW(gpu->evaluate(a.skeleton.rest_local.data(), 0.0, p.data(), n.data()), Error);
  EXPECT_THROW(gpu->evaluate(a.skeleton.rest_local.data(), t, 3, p.data(), n.data()), Error);
}

// The K = 4 model through the file (layout version 2) and `torqueskin pose --backend vulkan|gl`, one
// value per channel by joint name; the file is also what the lavapipe timing reads (tsk_gpu_bench).
TEST(GpuChannelsFile, PosedByTheCliOnEveryBackend) {
  const FittedAsset& a = base_asset();
  const TorqueModel m = several_channels(a.model, a.geometry, 4);
  const fs::path out = fs::path(TSK_SCRATCH_DIR) / "makehuman_arm_4ch.glb";
  write_fitted_asset((fs::path(TSK_SOURCE_DIR) / "samples" / "makehuman_arm" / "rig.glb").string(), m, out.string());
  const FittedAsset back = load_fitted_asset(out.string());
  ASSERT_EQ(back.model.channels.size(), 4u);
  std::string torques;
  for (const TorqueChannel& c : m.channels)
    torques += (torques.empty() ? "" : ",") + a.skeleton.name[c.node] + "=" + std::to_string(0.5 * (c.min + c.max));
  const std::string pose = (fs::path(TSK_SOURCE_DIR) / "samples" / "makehuman_arm" / "examples" / "003.glb").string();
  for (const char* backend : {"cpu", "vulkan", "gl"}) {
    const std::string posed = (fs::path(TSK_SCRATCH_DIR) / (std::string("posed_4ch_") + backend + ".glb")).string();
    const std::string cmd = std::string(TSK_CLI) + " --quiet pose " + out.string() + " --pose " + pose + " --torque " + torques +
                            " --backend " + backend + " -o " + posed;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_TRUE(fs::exists(posed)) << backend;
  }
}

}  // namespace
}  // namespace tsk

#else
TEST(GpuChannels, SkippedWithoutGlslRuntime) { GTEST_SKIP() << "built without the GLSL runtime (TSK_BUILD_GLSL=OFF)"; }
#endif
