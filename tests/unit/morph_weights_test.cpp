// Which morph weights shape a fitted mesh: the node's `weights` override the mesh's (glTF 2.0), by one
// rule (skeleton/morph_weights.h) in the loader and in lint, so the load-time weld check and lint's weld
// check agree on every asset. A morph target that moves one welded (non-representative) vertex away
// from its representative is a TSK_WELD_POSITION_MISMATCH exactly when the instance's weight for it is
// not zero.
#include <gtest/gtest.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/types.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "lint/lint.h"
#include "skeleton/morph_weights.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A small fitted arm, made once with the CLI.
const std::string& fitted_arm() {
  static const std::string bytes = [] {
    const fs::path dir = fs::temp_directory_path() / ("tsk_morph_weights_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string synth = std::string(TSK_CLI) + " --quiet synth arm --rings 8 --segments 8 -o " + (dir / "arm").string();
    const std::string fit = std::string(TSK_CLI) + " --quiet fit " + (dir / "arm" / "manifest.json").string() +
                            " --formulation lbs-relative -o " + (dir / "arm.glb").string();
    if (std::system(synth.c_str()) != 0 || std::system(fit.c_str()) != 0) return std::string();
    std::string b = read_file(dir / "arm.glb");
    fs::remove_all(dir);
    return b;
  }();
  return bytes;
}

std::string glb(std::string text, std::string bin) {
  while (text.size() % 4) text.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string out;
  auto put = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put(0x46546C67u);
  put(2);
  put(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  put(static_cast<uint32_t>(text.size()));
  put(0x4E4F534Au);
  out += text;
  put(static_cast<uint32_t>(bin.size()));
  put(0x004E4942u);
  out += bin;
  return out;
}

// The fitted arm with one morph target per primitive that moves a welded vertex off its representative,
// the mesh's default weights `mesh_weights` and, unless null, the node's `node_weights`.
std::string with_morph(const json& mesh_weights, const json* node_weights) {
  const std::string& arm = fitted_arm();
  uint32_t jlen = 0;
  std::memcpy(&jlen, arm.data() + 12, 4);
  json doc = json::parse(arm.substr(20, jlen));
  std::string bin = arm.substr(20 + jlen + 8);
  const tsk::FittedAsset asset = tsk::load_fitted_asset_from_memory(arm, "arm.glb", "");
  size_t moved = asset.model.weld_map.size();
  for (size_t v = 0; v < asset.model.weld_map.size() && moved == asset.model.weld_map.size(); ++v)
    if (asset.model.representative[asset.model.weld_map[v]] != v) moved = v;
  if (moved == asset.model.weld_map.size()) return {};  // nothing welded: the test cannot be made
  json& node = doc["nodes"][static_cast<size_t>(asset.model.mesh_node)];
  json& mesh = doc["meshes"][node["mesh"].get<size_t>()];
  const std::vector<uint32_t>& offset = asset.geometry.primitive_offset;
  for (size_t p = 0; p + 1 < offset.size(); ++p) {
    const uint32_t count = offset[p + 1] - offset[p];
    std::vector<float> delta(3 * count, 0.0f);
    if (moved >= offset[p] && moved < offset[p + 1]) delta[3 * (moved - offset[p])] = 0.05f;  // 5 cm along x
    while (bin.size() % 4) bin.push_back('\0');
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", 4 * delta.size()}});
    bin.append(reinterpret_cast<const char*>(delta.data()), 4 * delta.size());
    const bool has_moved = moved >= offset[p] && moved < offset[p + 1];
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", 5126},
                                {"count", count},
                                {"type", "VEC3"},
                                {"min", {0.0, 0.0, 0.0}},
                                {"max", {has_moved ? 0.05f : 0.0f, 0.0, 0.0}}});
    mesh["primitives"][p]["targets"] = json::array({{{"POSITION", doc["accessors"].size() - 1}}});
  }
  doc["buffers"][0]["byteLength"] = bin.size();
  mesh["weights"] = mesh_weights;
  if (node_weights) node["weights"] = *node_weights;
  return glb(doc.dump(), bin);
}

bool lint_finds_weld_mismatch(const std::string& bytes) {
  const tsk::lint::LintOutcome o = tsk::lint::lint_bytes(bytes, "arm.glb", "", tsk::lint::LintOptions{false});
  for (const tsk::lint::Message& m : o.messages.messages())
    if (m.code == "TSK_WELD_POSITION_MISMATCH") return true;
  return false;
}

bool loader_refuses_weld(const std::string& bytes) {
  try {
    tsk::load_fitted_asset_from_memory(bytes, "arm.glb", "");
  } catch (const tsk::Error& e) {
    return std::string(e.what()).find("TSK_WELD_POSITION_MISMATCH") != std::string::npos;
  }
  return false;
}

}  // namespace

TEST(MorphWeights, NodeWeightsOverrideMeshWeights) {
  const std::vector<double> node{0.5}, mesh{1.0}, none;
  EXPECT_EQ(tsk::instance_morph_weights(node, mesh), node);
  EXPECT_EQ(tsk::instance_morph_weights(none, mesh), mesh);
  EXPECT_TRUE(tsk::instance_morph_weights(none, none).empty());
}

TEST(MorphWeights, JsonIsReadAsTheLoaderReadsIt) {
  const json numbers = {0.25, 1}, mixed = {0.5, "x", 1.0}, text = "1";
  EXPECT_EQ(tsk::morph_weights_from_json(&numbers), (std::vector<double>{0.25, 1.0}));
  EXPECT_EQ(tsk::morph_weights_from_json(&mixed), (std::vector<double>{0.5}));
  EXPECT_TRUE(tsk::morph_weights_from_json(&text).empty());
  EXPECT_TRUE(tsk::morph_weights_from_json(nullptr).empty());
}

// The loader and lint refuse (or pass) the same assets, whichever weights the node and the mesh give.
TEST(MorphWeights, LoaderAndLintAgreeOnTheWeldCheck) {
  ASSERT_FALSE(fitted_arm().empty()) << "could not synthesise and fit the arm with " << TSK_CLI;
  struct Case {
    const char* what;
    json mesh;
    std::optional<json> node;
    bool mismatch;
  };
  const Case cases[] = {
      {"no node weights, mesh weight 1", {1.0}, std::nullopt, true},
      {"node weight 1 over mesh weight 0", {0.0}, json{1.0}, true},
      {"node weight 0 over mesh weight 1", {1.0}, json{0.0}, false},
      {"empty node weights (as absent), mesh weight 1", {1.0}, json::array(), true},
      {"node weights that are not numbers (as absent), mesh weight 1", {1.0}, json{"x"}, true},
  };
  for (const Case& c : cases) {
    const std::string bytes = with_morph(c.mesh, c.node ? &*c.node : nullptr);
    ASSERT_FALSE(bytes.empty()) << "the fitted arm has no welded vertex";
    EXPECT_EQ(loader_refuses_weld(bytes), c.mismatch) << c.what << ": the loader";
    EXPECT_EQ(lint_finds_weld_mismatch(bytes), c.mismatch) << c.what << ": lint";
  }
}
