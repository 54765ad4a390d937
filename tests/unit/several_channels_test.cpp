// Several torque channels in one model (docs/method.md §13): the manifest's "torques" form and its
// errors, the joint fit of a base predictor and per-channel deltas, each channel's effect kept to its
// region, layout version 2 through the file, and the CLI's `--torque JOINT=VALUE,...`.
//
// The data: the arm sample's rig and poses with two synthetic muscles in rest space, each driven by
// its own torque: an elbow channel bulging the upper arm's front and a shoulder channel bulging its
// top, their torques varied independently (the examples' shapes are LBS plus the skinned offsets,
// the rest formulations' own model of a corrective shape).
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fit/example_set.h"
#include "fit/unskinned_shape.h"
#include "model/vertex_skinning.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

const std::string kArm = std::string(TSK_SOURCE_DIR) + "/samples/arm";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": no such file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A manifest over the arm's rig and first examples, read from memory (its files from samples/arm).
ExampleSet load_manifest(const std::string& text) {
  return load_example_set_from_memory(
      text, "arm/manifest.json", [](const std::string& uri) { return read_file(kArm + "/" + uri.substr(std::string("arm/").size())); });
}

std::string two_channel_manifest(const std::string& example_torques, const std::string& channels = "") {
  return R"({"rig": "rig.glb", "torques": [)" +
         (channels.empty() ? std::string(R"({"joint": "elbow", "min": 0, "max": 40}, {"joint": "shoulder", "min": 0, "max": 20})")
                           : channels) +
         R"(], "examples": [)" + example_torques + "]}";
}

std::string example(int i, const std::string& torque) {
  char name[32];
  std::snprintf(name, sizeof name, "examples/%03d.glb", i);
  return std::string(R"({"file": ")") + name + R"(", "torque": )" + torque + "}";
}

void expect_error(const std::string& manifest, const std::string& fragment) {
  try {
    load_manifest(manifest);
    ADD_FAILURE() << "accepted: " << manifest;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A smooth bump of the rest shape around `centre` (radius r), along the outward direction from the bone axis.
std::vector<Vec3> bump(const ExampleSet& set, const Vec3& centre, double radius, double height) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : set.rest) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::vector<Vec3> out(set.rest.size(), Vec3::Zero());
  for (size_t v = 0; v < set.rest.size(); ++v) {
    const double d = (set.rest[v] - centre).norm() / radius;
    if (d >= 1.0) continue;
    const Vec3 dir = (set.rest[v] - centre).normalized();
    out[v] = height * (1.0 - d * d) * (1.0 - d * d) * dir;
  }
  return out;
}

struct TwoChannels {
  ExampleSet set;
  std::vector<Vec3> bump_elbow, bump_shoulder;
};

// The arm's 30 training examples (poses), with the elbow channel's torque as in the sample and the
// shoulder channel's torque cycling 0, 5, ..., 20 independently; shapes y = LBS + K(q)·(Σ g_k(τ̂_k) bump_k).
TwoChannels two_channel_set() {
  TwoChannels t{load_example_set(kArm + "/manifest.json"), {}, {}};
  ExampleSet& set = t.set;
  const int elbow = set.skeleton.find("elbow", true), shoulder = set.skeleton.find("shoulder", true);
  set.channels = {{"elbow", elbow, 0.0, 40.0, "N*m"}, {"shoulder", shoulder, 0.0, 20.0, "N*m"}};
  // Centres on the upper arm: the elbow's muscle two thirds down it, the shoulder's near its top.
  std::vector<Mat4> world;
  compute_world(set.skeleton, set.skeleton.rest_local, world);
  const Vec3 p_shoulder = world[shoulder].block<3, 1>(0, 3), p_elbow = world[elbow].block<3, 1>(0, 3);
  const double len = (p_elbow - p_shoulder).norm();
  t.bump_elbow = bump(set, p_shoulder + 0.65 * (p_elbow - p_shoulder), 0.3 * len, 0.03 * len);
  t.bump_shoulder = bump(set, p_shoulder + 0.12 * (p_elbow - p_shoulder), 0.25 * len, 0.025 * len);
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(set);
  for (size_t i = 0; i < set.examples.size(); ++i) {
    Example& e = set.examples[i];
    const double tau_s = 5.0 * static_cast<double>((i * 3 + i / 6) % 5);
    e.torques = {e.torque, tau_s};
    const double g1 = std::pow(e.torque / 40.0, 1.5), g2 = std::sqrt(tau_s / 20.0);
    std::vector<Mat4> w, jm;
    compute_world(set.skeleton, e.local, w);
    joint_matrices(set.rig, w, jm);
    for (size_t v = 0; v < e.shape.size(); ++v) {
      const Mat3 k = rest_offset_map(set.rig, jm.data(), set.weld.representative[v], rest_inverse[v]);
      e.shape[v] = e.lbs[v] + k * (g1 * t.bump_elbow[v] + g2 * t.bump_shoulder[v]);
    }
  }
  return t;
}

FitOptions rest_linear() {
  FitOptions o;
  o.formulation = Formulation::RestLinear;
  o.threads = 2;
  return o;
}

std::vector<Vec3> evaluate(const TorqueModel& m, const ExampleSet& set, const std::vector<Mat4>& local, std::vector<double> torques) {
  Evaluator ev(m, set.rig, set.skeleton);
  std::vector<float> pos(3 * set.rig.vertex_count());
  ev.evaluate(local.data(), torques.data(), torques.size(), pos.data(), nullptr);
  return ev.welded_positions();
}

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(SeveralChannelsManifest, ReadsTheTorquesForm) {
  std::string ex;
  for (int i = 0; i < 4; ++i)
    ex +=
        (i ? "," : "") + example(i, R"({"elbow": )" + std::to_string(i % 2 * 40) + R"(, "shoulder": )" + std::to_string(i / 2 * 20) + "}");
  const ExampleSet set = load_manifest(two_channel_manifest(ex));
  ASSERT_EQ(set.channels.size(), 2u);
  EXPECT_EQ(set.channels[1].name, "shoulder");
  EXPECT_EQ(set.channels[1].node, set.skeleton.find("shoulder", true));
  EXPECT_EQ(set.examples[3].torques, (std::vector<double>{40.0, 20.0}));
  EXPECT_DOUBLE_EQ(set.tau_hat(2, 1), 1.0);
  EXPECT_EQ(set.torque_node, set.channels[0].node);  // channel 0 mirrors the one-channel fields
}

TEST(SeveralChannelsManifest, OneChannelInTheTorquesFormIsTheOneChannelManifest) {
  const std::string ex = example(0, "0") + "," + example(1, R"({"elbow": 40})");
  const ExampleSet set =
      load_manifest(R"({"rig": "rig.glb", "torques": [{"joint": "elbow", "min": 0, "max": 40}], "examples": [)" + ex + "]}");
  EXPECT_FALSE(set.several_channels());
  EXPECT_TRUE(set.manifest.channels.empty());
  EXPECT_EQ(set.examples[1].torque, 40.0);
}

TEST(SeveralChannelsManifest, BadInputIsNamed) {
  const std::string ok0 = example(0, R"({"elbow": 0, "shoulder": 0})"), ok1 = example(1, R"({"elbow": 40, "shoulder": 20})");
  const std::string ok2 = example(2, R"({"elbow": 40, "shoulder": 0})"), ok3 = example(3, R"({"elbow": 0, "shoulder": 20})");
  // An example missing a channel's value; a channel it names that does not exist; a bare number.
  expect_error(two_channel_manifest(ok0 + "," + example(1, R"({"elbow": 40})")), "/examples/1/torque: has no value for channel 'shoulder'");
  expect_error(two_channel_manifest(ok0 + "," + example(1, R"({"elbow": 40, "shoulder": 1, "knee": 3})")),
               "/examples/1/torque/knee: names no channel; the channels are 'elbow', 'shoulder'");
  expect_error(two_channel_manifest(ok0 + "," + example(1, "40")), "/examples/1/torque: a manifest with several channels needs an object");
  // A joint that is not in the skin (the mesh node), two channels on one joint (by name and by index).
  expect_error(two_channel_manifest(example(0, R"({"elbow": 0, "arm_mesh": 0})") + "," + example(1, R"({"elbow": 40, "arm_mesh": 1})"),
                                    R"({"joint": "elbow"}, {"joint": "arm_mesh"})"),
               "/torques/1/joint: node 'arm_mesh' is not a joint");
  expect_error(two_channel_manifest(ok0, R"({"joint": "elbow"}, {"joint": "elbow"})"),
               "/torques/1/joint: channel 'elbow' is already /torques/0");
  expect_error(two_channel_manifest(example(0, R"({"elbow": 0, "2": 0})") + "," + example(1, R"({"elbow": 40, "2": 20})"),
                                    R"({"joint": "elbow"}, {"joint": 2})"),
               "/torques/1/joint: '2' is the joint of /torques/0");
  // A channel never at its maximum; two channels loaded together in every example.
  expect_error(two_channel_manifest(ok0 + "," + ok2 + "," + example(1, R"({"elbow": 40, "shoulder": 10})")),
               "no example has the maximum torque 20.000000 on channel 'shoulder'");
  expect_error(two_channel_manifest(ok0 + "," + ok1), "channels 'elbow' and 'shoulder' vary together in every example");
  EXPECT_NO_THROW(load_manifest(two_channel_manifest(ok0 + "," + ok1 + "," + ok2 + "," + ok3)));
}

// The joint fit reproduces held-out torque combinations, and each channel moves only its own region.
TEST(SeveralChannelsFit, SeparatesTheChannelsAndReproducesCombinations) {
  const TwoChannels t = two_channel_set();
  FitReport report;
  const TorqueModel m = fit_model(t.set, rest_linear(), &report);
  ASSERT_EQ(m.channels.size(), 2u);
  EXPECT_TRUE(m.predictor_max.empty());
  for (const TorqueChannel& c : m.channels) {
    EXPECT_GT(c.triangles.size(), 0u);
    EXPECT_LT(c.triangles.size(), m.active_triangles.size());  // a region, not the whole free surface
  }
  const ExampleSet& set = t.set;
  // A pose of the set at torque combinations no example has: exact ground truth from the bumps.
  const Example& e = set.examples[7];
  std::vector<Mat4> w, jm;
  compute_world(set.skeleton, e.local, w);
  joint_matrices(set.rig, w, jm);
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(set);
  double err = 0.0, lbs = 0.0;
  for (const auto& [te, ts] : std::vector<std::pair<double, double>>{{10, 15}, {30, 5}, {40, 20}, {20, 10}}) {
    const std::vector<Vec3> y = evaluate(m, set, e.local, {te, ts});
    const double g1 = std::pow(te / 40.0, 1.5), g2 = std::sqrt(ts / 20.0);
    for (size_t v = 0; v < y.size(); ++v) {
      const Mat3 k = rest_offset_map(set.rig, jm.data(), set.weld.representative[v], rest_inverse[v]);
      const Vec3 truth = e.lbs[v] + k * (g1 * t.bump_elbow[v] + g2 * t.bump_shoulder[v]);
      err += (y[v] - truth).squaredNorm();
      lbs += (e.lbs[v] - truth).squaredNorm();
    }
  }
  EXPECT_LT(err / lbs, 0.02) << "held-out combinations, MSE relative to LBS";
  // Loading the shoulder channel alone moves the surface where its bump is, and barely anywhere the
  // elbow's muscle alone lies (< 1% of its peak displacement).
  const std::vector<Vec3> base = evaluate(m, set, e.local, {0, 0}), loaded = evaluate(m, set, e.local, {0, 20});
  double peak = 0.0, outside = 0.0;
  for (size_t v = 0; v < base.size(); ++v) {
    const double d = (loaded[v] - base[v]).norm();
    peak = std::max(peak, d);
    if (t.bump_shoulder[v].isZero() && !t.bump_elbow[v].isZero()) outside = std::max(outside, d);
  }
  EXPECT_GT(peak, 0.5 * 0.025 * set.limb_length() / 3);
  EXPECT_LT(outside, 0.01 * peak) << "peak " << peak;
  std::printf(
      "two channels: triangles %zu, %zu of %zu active; held-out MSE/LBS %.4g; shoulder alone: peak %.4g, at the elbow's muscle %.3g of "
      "it\n",
      m.channels[0].triangles.size(), m.channels[1].triangles.size(), m.active_triangles.size(), err / lbs, peak, outside / peak);
}

// Layout version 2 through the file: the model read back evaluates exactly as the one fitted; lint
// is clean; the CLI takes one value per channel by joint name and refuses what it cannot use.
TEST(SeveralChannelsFile, RoundTripLintAndPose) {
  const TwoChannels t = two_channel_set();
  const TorqueModel m = fit_model(t.set, rest_linear());
  const fs::path dir = fs::path(TSK_SCRATCH_DIR) / "several_channels";
  fs::create_directories(dir);
  const std::string out = (dir / "two_channels.glb").string();
  write_fitted_asset(t.set.manifest.rig, m, out);
  const FittedAsset a = load_fitted_asset(out);
  ASSERT_EQ(a.model.channels.size(), 2u);
  EXPECT_EQ(a.model.channels[1].predictor_delta, m.channels[1].predictor_delta);
  EXPECT_EQ(a.model.channels[0].triangles, m.channels[0].triangles);
  const Example& e = t.set.examples[11];
  const std::vector<Vec3> mem = evaluate(m, t.set, e.local, {25, 7}), file = evaluate(a.model, t.set, e.local, {25, 7});
  for (size_t v = 0; v < mem.size(); ++v) ASSERT_EQ(mem[v], file[v]) << v;

  const std::string cli = TSK_CLI, pose = kArm + "/examples/011.glb", posed = (dir / "posed.glb").string();
  EXPECT_EQ(run(cli + " lint " + out), 0);
  EXPECT_EQ(run(cli + " pose " + out + " --pose " + pose + " --torque elbow=25,shoulder=7 -o " + posed), 0);
  EXPECT_EQ(run(cli + " pose " + out + " --pose " + pose + " --torque elbow=25 -o " + posed), 0);  // shoulder at its minimum
  EXPECT_EQ(run(cli + " pose " + out + " --pose " + pose + " --torque 25 -o " + posed), 2);        // which channel?
  EXPECT_EQ(run(cli + " pose " + out + " --pose " + pose + " --torque knee=3 -o " + posed), 2);    // no such channel
  EXPECT_EQ(run(cli + " pose " + out + " --pose " + pose + " --torque elbow=nan -o " + posed), 2);
  EXPECT_EQ(run(cli + " bench " + out + " --frames 3 --repetitions 1"), 0);
}
