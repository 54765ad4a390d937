// Animation clips (<torqueskin/animation.h>): keyframe interpolation against hand-computed values,
// the KHR_animation_pointer parser, and clips added to a fitted arm sampled and refused as the
// contract says (schemas/README.md "Animating the torque").
#include <gtest/gtest.h>
#include <torqueskin/animation.h>
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "animation/animation_pointer.h"
#include "animation/clip_reader.h"
#include "animation/keyframe_interpolation.h"

namespace fs = std::filesystem;
using namespace tsk;
using json = nlohmann::json;

namespace {

// ---- keyframe interpolation ----

double at(const std::vector<double>& times, const std::vector<double>& values, Interpolation mode, double t) {
  double v = 0;
  interpolate_keys(times, values, 1, mode, false, t, &v);
  return v;
}

TEST(KeyframeInterpolation, StepHoldsTheEarlierKey) {
  const std::vector<double> times = {0.0, 1.0, 3.0}, values = {2.0, 5.0, -1.0};
  EXPECT_EQ(at(times, values, Interpolation::Step, 0.0), 2.0);
  EXPECT_EQ(at(times, values, Interpolation::Step, 0.999), 2.0);
  EXPECT_EQ(at(times, values, Interpolation::Step, 1.0), 5.0);
  EXPECT_EQ(at(times, values, Interpolation::Step, 2.9), 5.0);
  EXPECT_EQ(at(times, values, Interpolation::Step, 3.0), -1.0);
}

TEST(KeyframeInterpolation, LinearBetweenKeysAndClampedOutside) {
  const std::vector<double> times = {1.0, 2.0, 4.0}, values = {2.0, 6.0, 0.0};
  EXPECT_DOUBLE_EQ(at(times, values, Interpolation::Linear, 1.25), 3.0);  // 2 + 0.25·4
  EXPECT_DOUBLE_EQ(at(times, values, Interpolation::Linear, 3.0), 3.0);   // 6 − 0.5·6
  EXPECT_EQ(at(times, values, Interpolation::Linear, -5.0), 2.0);         // before the first key
  EXPECT_EQ(at(times, values, Interpolation::Linear, 9.0), 0.0);          // after the last
}

TEST(KeyframeInterpolation, CubicSplineIsHermiteWithTangentsScaledByTheInterval) {
  // Keys at 0 and 2: values 1 and 3, out-tangent of key 0 = 4, in-tangent of key 1 = −2.
  // At s = 0.5 (t = 1): h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = −0.125; dt = 2:
  // p = 0.5·1 + 0.125·2·4 + 0.5·3 − 0.125·2·(−2) = 0.5 + 1 + 1.5 + 0.5 = 3.5.
  const std::vector<double> times = {0.0, 2.0};
  const std::vector<double> values = {/*key 0: in, value, out*/ 9.0, 1.0, 4.0, /*key 1*/ -2.0, 3.0, 7.0};
  EXPECT_DOUBLE_EQ(at(times, values, Interpolation::CubicSpline, 1.0), 3.5);
  // s = 0.25 (t = 0.5): h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = −3/64.
  const double expect = 27.0 / 32 * 1 + 9.0 / 64 * 2 * 4 + 5.0 / 32 * 3 + (-3.0 / 64) * 2 * (-2);
  EXPECT_DOUBLE_EQ(at(times, values, Interpolation::CubicSpline, 0.5), expect);
  EXPECT_EQ(at(times, values, Interpolation::CubicSpline, 0.0), 1.0);  // the key's value, not its tangent
  EXPECT_EQ(at(times, values, Interpolation::CubicSpline, 5.0), 3.0);
}

TEST(KeyframeInterpolation, SlerpTakesTheShorterArcAndStaysUnit) {
  // Identity and a 90° turn about z, the latter stored negated (−q is the same rotation): halfway
  // must be the 45° turn, not a turn of 45° + 180° the long way round.
  const double h = std::sqrt(0.5);
  const std::vector<double> times = {0.0, 1.0};
  const std::vector<double> values = {0, 0, 0, 1, 0, 0, -h, -h};
  double q[4];
  interpolate_keys(times, values, 4, Interpolation::Linear, true, 0.5, q);
  const double c = std::cos(M_PI / 8), s = std::sin(M_PI / 8);
  EXPECT_NEAR(q[0], 0, 1e-12);
  EXPECT_NEAR(q[1], 0, 1e-12);
  EXPECT_NEAR(std::abs(q[2]), s, 1e-12);
  EXPECT_NEAR(std::abs(q[3]), c, 1e-12);
  EXPECT_GT(q[2] * q[3], 0) << "the short arc turns +45° about z";
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
  // A third of the way: angle 30°.
  interpolate_keys(times, values, 4, Interpolation::Linear, true, 1.0 / 3, q);
  EXPECT_NEAR(std::abs(q[3]), std::cos(M_PI / 12), 1e-12);
}

TEST(KeyframeInterpolation, CubicSplineRotationsAreNormalised) {
  const std::vector<double> times = {0.0, 1.0};
  // Values identity and 90° about x, zero tangents: the Hermite blend at s = 0.5 is their average,
  // (h, 0, 0, 1 + h)/2, normalised.
  const double h = std::sqrt(0.5);
  std::vector<double> values(2 * 3 * 4, 0.0);
  values[4 + 3] = 1.0;  // key 0 value (0,0,0,1)
  values[12 + 4 + 0] = h, values[12 + 4 + 3] = h;
  double q[4];
  interpolate_keys(times, values, 4, Interpolation::CubicSpline, true, 0.5, q);
  const double n = std::sqrt(0.25 * h * h + 0.25 * (1 + h) * (1 + h));
  EXPECT_NEAR(q[0], 0.5 * h / n, 1e-12);
  EXPECT_NEAR(q[3], 0.5 * (1 + h) / n, 1e-12);
}

TEST(KeyframeInterpolation, Names) {
  Interpolation m;
  EXPECT_TRUE(interpolation_from_name("", m) && m == Interpolation::Linear);
  EXPECT_TRUE(interpolation_from_name("STEP", m) && m == Interpolation::Step);
  EXPECT_TRUE(interpolation_from_name("CUBICSPLINE", m) && m == Interpolation::CubicSpline);
  EXPECT_FALSE(interpolation_from_name("linear", m));
}

// ---- pointers ----

TEST(AnimationPointer, TheTwoTorqueFormsAndNodeProperties) {
  AnimationPointer p = parse_animation_pointer("/nodes/3/extensions/TSK_torque_skinning/torque/value");
  EXPECT_EQ(p.kind, PointerKind::Torque);
  EXPECT_EQ(p.index, 3);
  EXPECT_EQ(p.channel, -1);
  p = parse_animation_pointer("/nodes/0/extensions/TSK_torque_skinning/torques/12/value");
  EXPECT_EQ(p.kind, PointerKind::Torque);
  EXPECT_EQ(p.channel, 12);
  EXPECT_EQ(parse_animation_pointer("/nodes/7/rotation").kind, PointerKind::NodeRotation);
  EXPECT_EQ(parse_animation_pointer("/nodes/7/weights").kind, PointerKind::NodeWeights);
  p = parse_animation_pointer("/meshes/2/weights");
  EXPECT_EQ(p.kind, PointerKind::MeshWeights);
  EXPECT_EQ(p.index, 2);
  EXPECT_EQ(parse_animation_pointer("/materials/0/pbrMetallicRoughness/baseColorFactor").kind, PointerKind::Other);
  EXPECT_EQ(parse_animation_pointer("/nodes/0/extensions/KHR_lights_punctual/intensity").kind, PointerKind::Other);
}

TEST(AnimationPointer, MalformedTorquePointersAreNamed) {
  for (const char* bad : {"nodes/0/extensions/TSK_torque_skinning/torque/value", "/nodes/01/extensions/TSK_torque_skinning/torque/value",
                          "/nodes/-1/extensions/TSK_torque_skinning/torque/value", "/nodes/0/extensions/TSK_torque_skinning/torque/min",
                          "/nodes/0/extensions/TSK_torque_skinning/torques/x/value", "/nodes/0/extensions/TSK_torque_skinning/torques/0",
                          "/nodes/0/extensions/TSK_torque_skinning/torque/value/extra", "/nodes/a/rotation", "/a~2b"}) {
    const AnimationPointer p = parse_animation_pointer(bad);
    EXPECT_EQ(p.kind, PointerKind::Malformed) << bad;
    EXPECT_FALSE(p.problem.empty()) << bad;
  }
}

// ---- the clip reader on its own: a layout-version-2 model (several channels) ----

// Accessors held in memory: FLOAT data, SCALAR when one component.
class MemoryKeyframes : public KeyframeData {
 public:
  int add(std::vector<double> values, int components) {
    data_.push_back({std::move(values), components});
    return static_cast<int>(data_.size()) - 1;
  }
  bool describe(int64_t index, KeyframeAccessor& out) const override {
    if (index < 0 || index >= static_cast<int64_t>(data_.size())) return false;
    const auto& [v, nc] = data_[static_cast<size_t>(index)];
    out.component_type = 5126;
    out.components = nc;
    out.count = v.size() / static_cast<size_t>(nc);
    out.has_view = true;
    return true;
  }
  bool read(int64_t index, const std::string&, std::vector<double>& out) const override {
    out = data_[static_cast<size_t>(index)].first;
    return true;
  }

 private:
  std::vector<std::pair<std::vector<double>, int>> data_;
};

struct Found : IssueSink {
  std::vector<std::pair<std::string, std::string>> issues;  // code, pointer
  void add(const std::string& code, const std::string& pointer, const std::string&) override { issues.emplace_back(code, pointer); }
};

TEST(ClipReader, SeveralChannelsTakeTheIndexedForm) {
  MemoryKeyframes keys;
  const int t = keys.add({0.0, 1.0}, 1), a = keys.add({1.0, 3.0}, 1), b = keys.add({0.0, 15.0}, 1);
  auto pointer = [](const std::string& p) {
    return json{{"path", "pointer"}, {"extensions", {{"KHR_animation_pointer", {{"pointer", p}}}}}};
  };
  const std::string base = "/nodes/0/extensions/TSK_torque_skinning/";
  json root = {{"extensionsUsed", {"TSK_torque_skinning", "KHR_animation_pointer"}},
               {"nodes", {{{"name", "body"}, {"extensions", {{"TSK_torque_skinning", json::object()}}}}, {{"name", "elbow"}}}},
               {"animations",
                {{{"name", "both"},
                  {"samplers", {{{"input", t}, {"output", a}}, {{"input", t}, {"output", b}}}},
                  {"channels",
                   {{{"sampler", 0}, {"target", pointer(base + "torques/0/value")}},
                    {{"sampler", 1}, {"target", pointer(base + "torques/1/value")}}}}}}}};
  ClipModelTarget target;
  target.node = 0;
  target.several_channels = true;
  target.ranges = {{0.0, 40.0}, {0.0, 20.0}};
  Found found;
  const std::vector<Clip> clips = read_clips(root, target, keys, found);
  EXPECT_TRUE(found.issues.empty());
  ASSERT_EQ(clips.size(), 1u);
  ASSERT_EQ(clips[0].tracks.size(), 2u);
  EXPECT_EQ(clips[0].tracks[1].target, TrackTarget::Torque);
  EXPECT_EQ(clips[0].tracks[1].channel, 1);
  EXPECT_EQ(clips[0].tracks[1].values, (std::vector<double>{0.0, 15.0}));

  // The one-channel form, a channel the model lacks, and a key above channel 1's max of 20.
  root["animations"][0]["channels"][0]["target"] = pointer(base + "torque/value");
  root["animations"][0]["channels"][1]["target"] = pointer(base + "torques/2/value");
  Found bad;
  read_clips(root, target, keys, bad);
  ASSERT_EQ(bad.issues.size(), 2u);
  EXPECT_EQ(bad.issues[0], std::make_pair(std::string("TSK_ANIMATION_POINTER_TARGET"),
                                          std::string("/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer")));
  EXPECT_EQ(bad.issues[1].first, "TSK_ANIMATION_POINTER_TARGET");
  EXPECT_EQ(bad.issues[1].second, "/animations/0/channels/1/target/extensions/KHR_animation_pointer/pointer");
  root["animations"][0]["channels"][0]["target"] = pointer(base + "torques/1/value");
  root["animations"][0]["channels"][1]["target"] = pointer(base + "torques/0/value");  // channel 0 gets b's 15: fine
  root["animations"][0]["samplers"][0]["output"] = keys.add({0.0, 25.0}, 1);           // channel 1 gets 25 > 20
  Found range;
  read_clips(root, target, keys, range);
  ASSERT_EQ(range.issues.size(), 1u);
  EXPECT_EQ(range.issues[0], std::make_pair(std::string("TSK_ANIMATION_TORQUE_RANGE"), std::string("/animations/0/samplers/0/output")));
  // Pointer channels with KHR_animation_pointer undeclared: a warning at /extensionsUsed.
  root["animations"][0]["samplers"][0]["output"] = a;
  root["extensionsUsed"] = {"TSK_torque_skinning"};
  Found undeclared;
  read_clips(root, target, keys, undeclared);
  ASSERT_EQ(undeclared.issues.size(), 1u);
  EXPECT_EQ(undeclared.issues[0], std::make_pair(std::string("TSK_ANIMATION_POINTER_DECLARATION"), std::string("/extensionsUsed")));
}

// ---- clips on a fitted arm ----

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A GLB taken apart and put back together, with helpers to append float accessors.
struct Glb {
  json doc;
  std::string bin;

  explicit Glb(const std::string& bytes) {
    uint32_t jl = 0;
    std::memcpy(&jl, bytes.data() + 12, 4);
    doc = json::parse(bytes.substr(20, jl));
    const size_t b = 20 + jl;
    uint32_t bl = 0;
    std::memcpy(&bl, bytes.data() + b, 4);
    bin = bytes.substr(b + 8, bl);
  }
  std::string bytes() const {
    std::string j = doc.dump();
    while (j.size() % 4) j.push_back(' ');
    std::string b = bin;
    while (b.size() % 4) b.push_back('\0');
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const uint32_t total = static_cast<uint32_t>(12 + 8 + j.size() + 8 + b.size());
    return "glTF" + u32(2) + u32(total) + u32(static_cast<uint32_t>(j.size())) + "JSON" + j + u32(static_cast<uint32_t>(b.size())) +
           std::string("BIN\0", 4) + b;
  }
  // A FLOAT accessor of `type` over `values` (count = values / components); returns its index.
  int floats(const std::vector<float>& values, const std::string& type, int components) {
    while (bin.size() % 4) bin.push_back('\0');
    const size_t offset = bin.size();
    bin.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    doc["buffers"][0]["byteLength"] = bin.size();
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
    json acc = {{"bufferView", doc["bufferViews"].size() - 1},
                {"componentType", 5126},
                {"count", values.size() / static_cast<size_t>(components)},
                {"type", type}};
    if (type == "SCALAR" && !values.empty() && std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); })) {
      acc["min"] = {*std::min_element(values.begin(), values.end())};
      acc["max"] = {*std::max_element(values.begin(), values.end())};
    }
    doc["accessors"].push_back(acc);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
};

class ArmClips : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path arm = fs::path(TSK_SOURCE_DIR) / "samples" / "arm";
    const ExampleSet set = load_example_set((arm / "manifest.json").string());
    const TorqueModel model = fit_model(set, FitOptions{});
    const fs::path dir = fs::temp_directory_path() / ("tsk_animation_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    write_fitted_asset(set.manifest.rig, model, (dir / "fitted.glb").string());
    fitted_ = new std::string(read_bytes(dir / "fitted.glb"));
    fs::remove_all(dir);
  }
  static void TearDownTestSuite() { delete fitted_; }

  static const std::string* fitted_;

  // Without the sample's own clip (curl_10kg): each test adds the clips it checks.
  Glb glb() const {
    Glb g(*fitted_);
    g.doc.erase("animations");
    return g;
  }
  static int node_named(const Glb& g, const std::string& name) {
    for (size_t i = 0; i < g.doc["nodes"].size(); ++i)
      if (g.doc["nodes"][i].value("name", "") == name) return static_cast<int>(i);
    return -1;
  }
  static int ext_node(const Glb& g) {
    for (size_t i = 0; i < g.doc["nodes"].size(); ++i)
      if (g.doc["nodes"][i].contains("extensions") && g.doc["nodes"][i]["extensions"].contains("TSK_torque_skinning"))
        return static_cast<int>(i);
    return -1;
  }
  static std::string torque_pointer(const Glb& g) {
    return "/nodes/" + std::to_string(ext_node(g)) + "/extensions/TSK_torque_skinning/torque/value";
  }
  // Adds an animation `name` with one channel per (sampler, target) given.
  static void add_clip(Glb& g, const std::string& name, const json& samplers, const json& channels) {
    g.doc["animations"].push_back({{"name", name}, {"samplers", samplers}, {"channels", channels}});
    g.doc["extensionsUsed"].push_back("KHR_animation_pointer");
  }
  static json pointer_target(const std::string& p) {
    return {{"path", "pointer"}, {"extensions", {{"KHR_animation_pointer", {{"pointer", p}}}}}};
  }
  static FittedAsset load(const Glb& g) { return load_fitted_asset_from_memory(g.bytes(), "clip.glb", ""); }
  // The message load gives, or "" when it loads.
  static std::string load_error(const Glb& g) {
    try {
      load(g);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};
const std::string* ArmClips::fitted_ = nullptr;

TEST_F(ArmClips, SamplesJointRotationAndTorque) {
  Glb g = glb();
  const int elbow = node_named(g, "elbow");
  ASSERT_GE(elbow, 0);
  const float h = static_cast<float>(std::sqrt(0.5));
  const int times = g.floats({0.0f, 2.0f}, "SCALAR", 1);
  const int rot = g.floats({0, 0, 0, 1, h, 0, 0, h}, "VEC4", 4);  // elbow: 0° → 90° about x
  const int torque = g.floats({0.0f, 30.0f}, "SCALAR", 1);
  add_clip(g, "curl", {{{"input", times}, {"output", rot}}, {{"input", times}, {"output", torque}}},
           {{{"sampler", 0}, {"target", {{"node", elbow}, {"path", "rotation"}}}},
            {{"sampler", 1}, {"target", pointer_target(torque_pointer(g))}}});
  const FittedAsset a = load(g);
  const std::vector<ClipInfo> clips = list_clips(a);
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].name, "curl");
  EXPECT_EQ(clips[0].start, 0.0);
  EXPECT_EQ(clips[0].end, 2.0);
  EXPECT_EQ(find_clip(a, "curl"), 0u);
  EXPECT_EQ(find_clip(a, "0"), 0u);

  const ClipSample s = sample_clip(a, 0, 1.0);
  ASSERT_EQ(s.locals.size(), a.skeleton.size());
  ASSERT_EQ(s.torques.size(), 1u);
  EXPECT_TRUE(s.torque_animated[0]);
  EXPECT_DOUBLE_EQ(s.torques[0], 15.0);
  // Halfway: 45° about x, the elbow's stored translation kept.
  const Mat3 r = s.locals[static_cast<size_t>(elbow)].block<3, 3>(0, 0);
  EXPECT_NEAR(r(1, 1), std::cos(M_PI / 4), 1e-6);
  EXPECT_NEAR(r(2, 1), std::sin(M_PI / 4), 1e-6);
  const Vec3 moved = s.locals[static_cast<size_t>(elbow)].col(3).head<3>();
  const Vec3 stored = a.skeleton.rest_local[static_cast<size_t>(elbow)].col(3).head<3>();
  EXPECT_EQ(moved, stored);
  for (size_t n = 0; n < a.skeleton.size(); ++n)
    if (static_cast<int>(n) != elbow) {
      EXPECT_EQ(s.locals[n], a.skeleton.rest_local[n]) << "node " << n << " is not animated";
    }
  // Clamped to the clip's range.
  EXPECT_DOUBLE_EQ(sample_clip(a, 0, -3.0).torques[0], 0.0);
  EXPECT_DOUBLE_EQ(sample_clip(a, 0, 10.0).torques[0], 30.0);
  EXPECT_THROW(sample_clip(a, 0, std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(sample_clip(a, 1, 0.0), Error);
}

TEST_F(ArmClips, UnanimatedTorqueTakesValueElseMin) {
  Glb g = glb();
  const int elbow = node_named(g, "elbow");
  const int times = g.floats({0.0f, 1.0f}, "SCALAR", 1);
  const int tr = g.floats({0, 0, 0, 0, 0.1f, 0}, "VEC3", 3);
  add_clip(g, "move", {{{"input", times}, {"output", tr}}}, {{{"sampler", 0}, {"target", {{"node", elbow}, {"path", "translation"}}}}});
  const FittedAsset plain = load(g);
  const ClipSample s = sample_clip(plain, 0, 0.5);
  EXPECT_FALSE(s.torque_animated[0]);
  EXPECT_EQ(s.torques[0], plain.model.torque_min);
  EXPECT_NEAR(s.locals[static_cast<size_t>(elbow)](1, 3), 0.05, 1e-7);
  g.doc["nodes"][ext_node(g)]["extensions"]["TSK_torque_skinning"]["torque"]["value"] = 12.5;
  const FittedAsset valued = load(g);
  ASSERT_TRUE(valued.model.torque_value.has_value());
  EXPECT_EQ(sample_clip(valued, 0, 0.5).torques[0], 12.5);
  g.doc["nodes"][ext_node(g)]["extensions"]["TSK_torque_skinning"]["torque"]["value"] = 1e6;
  EXPECT_NE(load_error(g).find("TSK_TORQUE_VALUE_RANGE"), std::string::npos) << load_error(g);
}

TEST_F(ArmClips, StepAndCubicSplineTorque) {
  Glb g = glb();
  const int times = g.floats({0.0f, 1.0f, 2.0f}, "SCALAR", 1);
  const int step = g.floats({5.0f, 20.0f, 10.0f}, "SCALAR", 1);
  // CUBICSPLINE, 3 keys × (in, value, out).
  const int cubic = g.floats({0, 0, 8, -4, 20, 0, 0, 10, 0}, "SCALAR", 1);
  add_clip(g, "step", {{{"input", times}, {"output", step}, {"interpolation", "STEP"}}},
           {{{"sampler", 0}, {"target", pointer_target(torque_pointer(g))}}});
  add_clip(g, "cubic", {{{"input", times}, {"output", cubic}, {"interpolation", "CUBICSPLINE"}}},
           {{{"sampler", 0}, {"target", pointer_target(torque_pointer(g))}}});
  const FittedAsset a = load(g);
  EXPECT_EQ(sample_clip(a, 0, 0.99).torques[0], 5.0);
  EXPECT_EQ(sample_clip(a, 0, 1.5).torques[0], 20.0);
  // Key 0 → 1 at s = 0.5, dt = 1: 0.5·0 + 0.125·8 + 0.5·20 − 0.125·(−4) = 11.5.
  EXPECT_DOUBLE_EQ(sample_clip(a, find_clip(a, "cubic"), 0.5).torques[0], 11.5);
}

TEST_F(ArmClips, UnknownClipListsTheClips) {
  Glb g = glb();
  const int times = g.floats({0.0f, 1.0f}, "SCALAR", 1);
  const int torque = g.floats({0.0f, 1.0f}, "SCALAR", 1);
  add_clip(g, "lift", {{{"input", times}, {"output", torque}}}, {{{"sampler", 0}, {"target", pointer_target(torque_pointer(g))}}});
  const FittedAsset a = load(g);
  try {
    find_clip(a, "wave");
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("clip.glb"), std::string::npos) << m;
    EXPECT_NE(m.find("'wave'"), std::string::npos) << m;
    EXPECT_NE(m.find("'lift' (0)"), std::string::npos) << m;
  }
  EXPECT_THROW(find_clip(a, "1"), Error);
}

// Each bad clip is refused at load with its code and the channel's (or sampler's) pointer.
TEST_F(ArmClips, BadClipsAreRefusedNamingThem) {
  struct Case {
    const char* what;
    const char* code;
    const char* pointer;
    std::function<void(Glb&)> make;
  };
  auto torque_clip = [](Glb& g, const std::vector<float>& t, const std::vector<float>& v, const std::string& pointer) {
    const int times = g.floats(t, "SCALAR", 1), values = g.floats(v, "SCALAR", 1);
    add_clip(g, "bad", {{{"input", times}, {"output", values}}}, {{{"sampler", 0}, {"target", pointer_target(pointer)}}});
  };
  const std::vector<Case> cases = {
      {"times not increasing", "TSK_ANIMATION_INPUT_INVALID", "/animations/0/samplers/0/input",
       [&](Glb& g) {
         torque_clip(g, {0, 1, 1}, {0, 1, 2}, torque_pointer(g));
       }},
      {"times not finite", "is not finite", "/animations/0/samplers/0/input",
       [&](Glb& g) {
         torque_clip(g, {0, std::numeric_limits<float>::infinity()}, {0, 1}, torque_pointer(g));
       }},
      {"output count", "TSK_ANIMATION_OUTPUT_INVALID", "/animations/0/samplers/0/output",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1, 2}, torque_pointer(g));
       }},
      {"torque out of range", "TSK_ANIMATION_TORQUE_RANGE", "/animations/0/samplers/0/output",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 400}, torque_pointer(g));
       }},
      {"torque value not finite", "not finite", "/animations/0/samplers/0/output",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, std::numeric_limits<float>::quiet_NaN()}, torque_pointer(g));
       }},
      {"pointer to a channel that does not exist", "TSK_ANIMATION_POINTER_TARGET", "/animations/0/channels/0/target/extensions",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, "/nodes/" + std::to_string(ext_node(g)) + "/extensions/TSK_torque_skinning/torques/3/value");
       }},
      {"pointer of neither form", "TSK_ANIMATION_POINTER_TARGET", "/animations/0/channels/0/target/extensions",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, "/nodes/" + std::to_string(ext_node(g)) + "/extensions/TSK_torque_skinning/torque/max");
       }},
      {"pointer to a node without the extension", "TSK_ANIMATION_POINTER_TARGET", "/animations/0/channels/0/target/extensions",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1},
                     "/nodes/" + std::to_string(node_named(g, "elbow")) + "/extensions/TSK_torque_skinning/torque/value");
       }},
      {"pointer to a node that does not exist", "TSK_ANIMATION_POINTER_TARGET", "/animations/0/channels/0/target/extensions",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, "/nodes/99/extensions/TSK_torque_skinning/torque/value");
       }},
      {"torque output not FLOAT", "TSK_ANIMATION_TORQUE_OUTPUT", "/animations/0/samplers/0/output",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, torque_pointer(g));
         json& acc = g.doc["accessors"][g.doc["accessors"].size() - 1];
         acc["componentType"] = 5123;  // UNSIGNED_SHORT, normalized
         acc["normalized"] = true;
       }},
      {"two channels on one property", "TSK_ANIMATION_CHANNEL_DUPLICATE", "/animations/0/channels/1",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, torque_pointer(g));
         g.doc["animations"][0]["channels"].push_back(g.doc["animations"][0]["channels"][0]);
       }},
      {"channel on a matrix node", "TSK_ANIMATION_MATRIX_NODE", "/animations/0/channels/0",
       [&](Glb& g) {
         const int wrist = node_named(g, "wrist");
         json& n = g.doc["nodes"][wrist];
         // The same transform as a matrix, so only the animation is wrong.
         const json t = n["translation"], r = n["rotation"];
         Mat4 m = Mat4::Identity();
         m.block<3, 3>(0, 0) =
             Quat(r[3].get<double>(), r[0].get<double>(), r[1].get<double>(), r[2].get<double>()).normalized().toRotationMatrix();
         m.block<3, 1>(0, 3) = Vec3(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
         n.erase("translation");
         n.erase("rotation");
         n["matrix"] = json::array();
         for (int i = 0; i < 16; ++i) n["matrix"].push_back(m(i % 4, i / 4));
         const int times = g.floats({0, 1}, "SCALAR", 1), v = g.floats({0, 0, 0, 0, 0, 0}, "VEC3", 3);
         add_clip(g, "bad", {{{"input", times}, {"output", v}}},
                  {{{"sampler", 0}, {"target", {{"node", wrist}, {"path", "translation"}}}}});
       }},
      {"channel on a node that does not exist", "UNRESOLVED_REFERENCE", "/animations/0/channels/0/target/node",
       [&](Glb& g) {
         const int times = g.floats({0, 1}, "SCALAR", 1), v = g.floats({0, 0, 0, 0, 0, 0}, "VEC3", 3);
         add_clip(g, "bad", {{{"input", times}, {"output", v}}}, {{{"sampler", 0}, {"target", {{"node", 42}, {"path", "translation"}}}}});
       }},
      // The load guard refuses it before tinygltf reads a byte, naming the accessor.
      {"accessor count past its bytes", "need 4000000 bytes", "/accessors/",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, torque_pointer(g));
         g.doc["accessors"][g.doc["accessors"].size() - 2]["count"] = 1000000;  // the times
         g.doc["accessors"][g.doc["accessors"].size() - 1]["count"] = 1000000;
       }},
      {"animated morph weights of the model's node", "TSK_ANIMATION_MORPH_WEIGHTS", "/animations/0/channels/0",
       [&](Glb& g) {
         const int times = g.floats({0, 1}, "SCALAR", 1), v = g.floats({0, 1}, "SCALAR", 1);
         add_clip(g, "bad", {{{"input", times}, {"output", v}}},
                  {{{"sampler", 0}, {"target", {{"node", ext_node(g)}, {"path", "weights"}}}}});
       }},
      {"animated morph weights of the model's mesh", "TSK_ANIMATION_MORPH_WEIGHTS", "/animations/0/channels/0/target/extensions",
       [&](Glb& g) {
         const int mesh = g.doc["nodes"][ext_node(g)]["mesh"];
         torque_clip(g, {0, 1}, {0, 1}, "/meshes/" + std::to_string(mesh) + "/weights");
       }},
      {"unknown interpolation", "TSK_ANIMATION_SAMPLER_INVALID", "/animations/0/samplers/0/interpolation",
       [&](Glb& g) {
         torque_clip(g, {0, 1}, {0, 1}, torque_pointer(g));
         g.doc["animations"][0]["samplers"][0]["interpolation"] = "BEZIER";
       }},
  };
  for (const Case& c : cases) {
    Glb g = glb();
    c.make(g);
    const std::string m = load_error(g);
    EXPECT_NE(m.find("clip.glb"), std::string::npos) << c.what << ": " << m;
    EXPECT_NE(m.find(c.code), std::string::npos) << c.what << ": " << m;
    EXPECT_NE(m.find(c.pointer), std::string::npos) << c.what << ": " << m;
  }
}

// Pointers the model does not evaluate (a material's colour) are left alone, not refused.
TEST_F(ArmClips, OtherPointersAreIgnored) {
  Glb g = glb();
  const int times = g.floats({0.0f, 1.0f}, "SCALAR", 1);
  const int v = g.floats({0, 0, 0, 1, 1, 1, 1, 1}, "VEC4", 4);
  add_clip(g, "colour", {{{"input", times}, {"output", v}}},
           {{{"sampler", 0}, {"target", pointer_target("/materials/0/pbrMetallicRoughness/baseColorFactor")}}});
  const FittedAsset a = load(g);
  const ClipSample s = sample_clip(a, 0, 0.5);
  EXPECT_FALSE(s.torque_animated[0]);
  EXPECT_EQ(s.locals, a.skeleton.rest_local);
}

}  // namespace
