// Bad input to `fit` gets a clear error naming the file and what is wrong.
#include <gtest/gtest.h>
#include <torqueskin/fit.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fit/example_set.h"
#include "synth/limb_samples.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

struct ArmFolder {
  std::string dir;
  nlohmann::ordered_json manifest;
  ArmFolder() {
    dir = (fs::temp_directory_path() / ("tsk_manifest_" + std::to_string(::getpid()))).string();
    if (!fs::exists(dir + "/manifest.json")) synth::write_limb_samples(synth::Limb::Arm, dir, {});
    std::ifstream in(dir + "/manifest.json");
    manifest = nlohmann::ordered_json::parse(in);
  }
  std::string write(const nlohmann::ordered_json& m, const std::string& name = "broken.json") const {
    const std::string p = dir + "/" + name;
    std::ofstream(p) << m.dump(2);
    return p;
  }
};

const ArmFolder& arm() {
  static const ArmFolder a;
  return a;
}

std::string error_of(const std::string& manifest_path, int fr = 2, int fs_degree = 2) {
  try {
    const ExampleSet set = load_example_set(manifest_path);
    FitOptions opt;
    opt.fr_degree = fr;
    opt.fs_degree = fs_degree;
    fit_model(set, opt);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ManifestErrors, MissingExampleFileNamesIt) {
  auto m = arm().manifest;
  m["examples"][3]["file"] = "examples/nope.glb";
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("nope.glb"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(ManifestErrors, UnknownTorqueJoint) {
  auto m = arm().manifest;
  m["torque"]["joint"] = "knee";
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("/torque/joint"), std::string::npos) << msg;
  EXPECT_NE(msg.find("knee"), std::string::npos) << msg;
}

TEST(ManifestErrors, TorqueJointByNodeIndex) {
  auto m = arm().manifest;
  const ExampleSet set = load_example_set(arm().dir + "/manifest.json");
  m["torque"]["joint"] = set.torque_node;  // an integer node index is accepted
  EXPECT_EQ(error_of(arm().write(m)), "");
}

TEST(ManifestErrors, VertexCountMismatch) {
  synth::SynthOptions coarse;
  coarse.rings = 10;
  coarse.segments = 8;
  synth::write_limb_samples(synth::Limb::Arm, arm().dir + "/coarse", coarse);
  auto m = arm().manifest;
  m["examples"][4]["file"] = "coarse/examples/004.glb";
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("coarse/examples/004.glb"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vertices"), std::string::npos) << msg;
}

TEST(ManifestErrors, AnExampleIsNotARig) {
  auto m = arm().manifest;
  m["rig"] = "heldout/000.glb";  // example files hold static meshes, no skin
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("skin"), std::string::npos) << msg;
}

TEST(ManifestErrors, NoExampleAtMaximumTorque) {
  auto m = arm().manifest;
  nlohmann::ordered_json kept = nlohmann::ordered_json::array();
  for (const auto& e : m["examples"])
    if (e["torque"].get<double>() < 40) kept.push_back(e);
  m["examples"] = kept;
  m["torque"]["max"] = 40;
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("maximum torque"), std::string::npos) << msg;
}

TEST(ManifestErrors, TooFewTorquesForTheDegree) {
  auto m = arm().manifest;
  nlohmann::ordered_json kept = nlohmann::ordered_json::array();
  for (const auto& e : m["examples"]) {
    const double t = e["torque"].get<double>();
    if (t == 0 || t == 40 || t == 20) kept.push_back(e);
  }
  m["examples"] = kept;  // three distinct torques: a cubic needs four
  const std::string msg = error_of(arm().write(m), 3, 2);
  EXPECT_NE(msg.find("broken.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("distinct"), std::string::npos) << msg;
  EXPECT_EQ(error_of(arm().write(m), 2, 2), "");
}

TEST(ManifestErrors, NotJson) {
  std::ofstream(arm().dir + "/garbage.json") << "{\"rig\": ";
  const std::string msg = error_of(arm().dir + "/garbage.json");
  EXPECT_NE(msg.find("garbage.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("JSON"), std::string::npos) << msg;
}

TEST(ManifestErrors, MissingExamplesKey) {
  auto m = arm().manifest;
  m.erase("examples");
  const std::string msg = error_of(arm().write(m));
  EXPECT_NE(msg.find("/examples"), std::string::npos) << msg;
}
