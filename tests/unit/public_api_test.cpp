// The public API as an engine or tool uses it: public headers only (no libtorqueskin/src), and the
// from-memory loaders agree with the path-based ones.
#include <gtest/gtest.h>
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/pose.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <string>

namespace fs = std::filesystem;
using namespace tsk;

namespace {

const fs::path kArm = fs::path(TSK_SOURCE_DIR) / "samples" / "arm";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(p.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("tsk_public_api_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(PublicApi, ExampleSetFromMemoryEqualsFromPath) {
  const ExampleSet a = load_example_set((kArm / "manifest.json").string());
  std::vector<std::string> asked;
  const ExampleSet b = load_example_set_from_memory(read_bytes(kArm / "manifest.json"), "manifest.json", [&](const std::string& uri) {
    asked.push_back(uri);
    return read_bytes(kArm / uri);
  });
  ASSERT_EQ(a.examples.size(), b.examples.size());
  EXPECT_EQ(asked.front(), "rig.glb");
  EXPECT_EQ(a.weld.weld_map, b.weld.weld_map);
  for (size_t i = 0; i < a.examples.size(); ++i) {
    EXPECT_EQ(a.examples[i].torque, b.examples[i].torque);
    ASSERT_EQ(a.examples[i].shape.size(), b.examples[i].shape.size());
    for (size_t v = 0; v < a.examples[i].shape.size(); ++v) EXPECT_EQ(a.examples[i].shape[v], b.examples[i].shape[v]);
  }
  const TorqueModel ma = fit_model(a, FitOptions{}), mb = fit_model(b, FitOptions{});
  EXPECT_EQ(ma.factor_values, mb.factor_values);
  EXPECT_EQ(ma.predictor_max, mb.predictor_max);
  EXPECT_EQ(ma.rotation_blend, mb.rotation_blend);
}

TEST(PublicApi, MissingFileFromMemoryNamesIt) {
  try {
    load_example_set_from_memory(read_bytes(kArm / "manifest.json"), "manifest.json", [](const std::string& uri) -> std::string {
      if (uri == "rig.glb") return read_bytes(kArm / uri);
      throw Error(uri + ": no such file in memory");
    });
    FAIL() << "expected tsk::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("examples/"), std::string::npos) << e.what();
  }
}

TEST(PublicApi, FittedAssetByPathAndFromMemory) {
  const ExampleSet set = load_example_set((kArm / "manifest.json").string());
  const TorqueModel model = fit_model(set, FitOptions{});
  const fs::path out = scratch() / "fitted.glb";
  write_fitted_asset(set.manifest.rig, model, out.string());
  const FittedAsset a = load_fitted_asset(out.string());
  const FittedAsset b = load_fitted_asset_from_memory(read_bytes(out), "fitted.glb", "");
  EXPECT_TRUE(a.document != nullptr);
  EXPECT_EQ(a.model.factor_values, model.factor_values);
  EXPECT_EQ(b.model.factor_values, model.factor_values);
  EXPECT_EQ(b.model.mesh_node, a.model.mesh_node);
  EXPECT_EQ(b.geometry.vertex_count(), a.geometry.vertex_count());

  // Choosing the node: by name, by index; a wrong choice says what to do without naming CLI flags.
  FittedAssetOptions by_name;
  by_name.node = a.skeleton.name[a.model.mesh_node];
  EXPECT_EQ(load_fitted_asset(out.string(), by_name).model.mesh_node, a.model.mesh_node);
  FittedAssetOptions by_index;
  by_index.node = std::to_string(a.model.mesh_node);
  EXPECT_EQ(load_fitted_asset_from_memory(read_bytes(out), "fitted.glb", "", by_index).model.mesh_node, a.model.mesh_node);
  for (const std::string& wrong : std::vector<std::string>{"no such node", std::to_string(a.model.torque_node)}) {
    FittedAssetOptions o;
    o.node = wrong;
    try {
      load_fitted_asset(out.string(), o);
      FAIL() << "expected tsk::Error for " << wrong;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("TSK_torque_skinning"), std::string::npos) << e.what();
    }
  }

  // Poses: from a path and from memory alike.
  const fs::path pose = kArm / "heldout" / "000.glb";
  std::vector<std::string> w1, w2;
  const std::vector<Mat4> p1 = load_pose(pose.string(), a.skeleton, &w1);
  const std::vector<Mat4> p2 = load_pose_from_memory(read_bytes(pose), "000.glb", "", a.skeleton, &w2);
  ASSERT_EQ(p1.size(), p2.size());
  for (size_t i = 0; i < p1.size(); ++i) EXPECT_EQ(p1[i], p2[i]);

  // The loaded skeleton requires its skin joints: a pose lacking one is refused naming it, or with
  // MissingJoints::rest kept at rest with a warning.
  ASSERT_FALSE(a.skeleton.skin_joints.empty());
  Skeleton renamed = a.skeleton;
  const int joint = renamed.skin_joints.back();
  renamed.name[joint] = "joint_the_pose_lacks";
  try {
    load_pose(pose.string(), renamed, nullptr);
    FAIL() << "expected tsk::Error for a pose lacking a skin joint";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'joint_the_pose_lacks'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--missing-joints rest"), std::string::npos) << e.what();
  }
  set_missing_joints(MissingJoints::rest);
  std::vector<std::string> w3;
  const std::vector<Mat4> p3 = load_pose(pose.string(), renamed, &w3);
  set_missing_joints(MissingJoints::refuse);
  EXPECT_EQ(p3[joint], renamed.rest_local[joint]);
  ASSERT_FALSE(w3.empty());
  EXPECT_NE(w3.front().find("kept at their rest transform"), std::string::npos) << w3.front();
  fs::remove_all(out.parent_path());
}
