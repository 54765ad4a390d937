// The loader on real third-party assets (../shared/data, README there) and on a small asset built here
// with every quirk those lack: Draco 2.1 / 2.2 against the plain files, non-indexed geometry,
// unnormalized weights, several skins on non-root nodes, JOINTS_1/WEIGHTS_1, KHR_mesh_quantization,
// sparse accessors, morph targets (morph first, then skin), matrix and TRS nodes.
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "io/gltf_load.h"
#include "mesh/weld.h"
#include "skeleton/asset_inspection.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>
#include "util/gltf_builder.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

const std::string kData = std::string(TSK_SHARED_DIR) + "/data";

// ctest label shared-data: these tests skip when the shared data folder is absent, and fail then
// when TSK_REQUIRE_SHARED_DATA=1 (CI sets it, so a CI run can never pass by skipping them).
bool shared_data_required() {
  const char* v = std::getenv("TSK_REQUIRE_SHARED_DATA");
  return v && std::string(v) == "1";
}
#define SKIP_WITHOUT_SHARED_DATA()                                                                \
  do {                                                                                            \
    if (!fs::is_directory(kData)) {                                                               \
      if (shared_data_required()) FAIL() << kData << " not found, and TSK_REQUIRE_SHARED_DATA=1"; \
      GTEST_SKIP() << kData << " not found";                                                      \
    }                                                                                             \
  } while (0)

struct Loaded {
  tinygltf::Model model;
  Skeleton skeleton;
  MeshGeometry geometry;
  WeldedMesh weld;
  std::vector<Vec3> rest;  // per welded vertex, world space (LBS at the rest pose)
};

Loaded load(const std::string& rel, int node = -1) {
  Loaded l;
  const std::string path = kData + "/" + rel;
  load_gltf(path, l.model);
  l.skeleton = read_skeleton(l.model, path);
  if (node < 0) node = skinned_mesh_nodes(l.model).at(0);
  l.geometry = read_mesh_geometry(l.model, node, path);
  l.weld = weld_vertices(l.geometry.positions, l.geometry.triangles);
  std::vector<Mat4> world;
  compute_world(l.skeleton, l.skeleton.rest_local, world);
  const std::vector<Vec3> all = world_positions(l.geometry, l.skeleton, world);
  for (uint32_t r : l.weld.representative) l.rest.push_back(all[r]);
  return l;
}

void bbox(const std::vector<Vec3>& p, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(1e300);
  hi = Vec3::Constant(-1e300);
  for (const Vec3& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
}

// Every variant of an asset gives the same welded surface: same welded vertex count, same rest bounding
// box (Draco quantizes positions: within 1e-3 of the diagonal), weights summing to 1.
void expect_same_surface(const std::vector<std::string>& variants, size_t welded, size_t renormalized) {
  SKIP_WITHOUT_SHARED_DATA();
  Vec3 lo0 = Vec3::Zero(), hi0 = Vec3::Zero();
  for (size_t i = 0; i < variants.size(); ++i) {
    SCOPED_TRACE(variants[i]);
    const Loaded l = load(variants[i]);
    EXPECT_EQ(l.weld.size(), welded);
    EXPECT_EQ(l.geometry.renormalized_vertices, renormalized);
    for (size_t v = 0; v < l.geometry.vertex_count(); ++v) {
      double s = 0;
      for (uint32_t k = l.geometry.influence_offset[v]; k < l.geometry.influence_offset[v + 1]; ++k) s += l.geometry.influence_weight[k];
      ASSERT_NEAR(s, 1.0, 1e-12);
    }
    Vec3 lo, hi;
    bbox(l.rest, lo, hi);
    if (i == 0) {
      lo0 = lo;
      hi0 = hi;
      continue;
    }
    const double diag = (hi0 - lo0).norm();
    EXPECT_LT((lo - lo0).norm(), 1e-3 * diag);
    EXPECT_LT((hi - hi0).norm(), 1e-3 * diag);
  }
}

}  // namespace

TEST(RealAssets, RiggedSimpleVariantsAgree) {
  expect_same_surface(
      {"RiggedSimple/glTF/RiggedSimple.gltf", "RiggedSimple/glTF-Binary/RiggedSimple.glb", "RiggedSimple/glTF-Embedded/RiggedSimple.gltf",
       "RiggedSimple/glTF-Draco-legacy2017/RiggedSimple.gltf", "RiggedSimple/glTF-Draco-regenerated/RiggedSimple.draco.glb"},
      96, 0);
}

TEST(RealAssets, RiggedFigureVariantsAgreeAndWeightsAreRenormalized) {
  expect_same_surface(
      {"RiggedFigure/glTF/RiggedFigure.gltf", "RiggedFigure/glTF-Binary/RiggedFigure.glb", "RiggedFigure/glTF-Embedded/RiggedFigure.gltf",
       "RiggedFigure/glTF-Draco-legacy2017/RiggedFigure.gltf", "RiggedFigure/glTF-Draco-regenerated/RiggedFigure.draco.glb"},
      130, 31);
}

TEST(RealAssets, CesiumManVariantsAgree) {
  expect_same_surface({"CesiumMan/glTF/CesiumMan.gltf", "CesiumMan/glTF-Binary/CesiumMan.glb",
                       "CesiumMan/glTF-Draco-legacy2017/CesiumMan.gltf", "CesiumMan/glTF-Draco-regenerated/CesiumMan.draco.glb"},
                      2338, 210);
}

TEST(RealAssets, FoxNonIndexedWeldsLikeTheDracoCopy) {
  expect_same_surface({"Fox/glTF-Binary/Fox.glb", "Fox/glTF-Draco-regenerated/Fox.draco.glb"}, 290, 0);
  SKIP_WITHOUT_SHARED_DATA();
  const Loaded l = load("Fox/glTF-Binary/Fox.glb");
  EXPECT_EQ(l.geometry.vertex_count(), 1728u);
  EXPECT_EQ(l.geometry.triangles.size(), 576u);
  EXPECT_EQ(l.weld.collapsed_triangles, 0u);
}

TEST(RealAssets, LegacyDracoUsesDecodedCounts) {
  SKIP_WITHOUT_SHARED_DATA();
  // The JSON says 370 / 3,273; Draco decodes 367 / 3,572 points.
  EXPECT_EQ(load("RiggedFigure/glTF-Draco-legacy2017/RiggedFigure.gltf").geometry.vertex_count(), 367u);
  EXPECT_EQ(load("CesiumMan/glTF-Draco-legacy2017/CesiumMan.gltf").geometry.vertex_count(), 3572u);
}

TEST(RealAssets, RobotExpressiveHasFourSkinsOnNonRootNodes) {
  SKIP_WITHOUT_SHARED_DATA();
  const AssetInspection a = inspect_asset(kData + "/RobotExpressive/RobotExpressive.glb");
  ASSERT_EQ(a.meshes.size(), 4u);
  for (const auto& m : a.meshes) {
    EXPECT_FALSE(m.root) << m.label;
    EXPECT_TRUE(m.error.empty()) << m.error;
    EXPECT_EQ(m.joints.size(), 43u);
  }
  EXPECT_EQ(inspect_asset(kData + "/RobotExpressive/RobotExpressive.glb", "HandR_2").meshes.at(0).vertices, 298u);
  try {
    inspect_asset(kData + "/RobotExpressive/RobotExpressive.glb", "Hand");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("candidates: 'HandR_1', 'HandR_2', 'HandL_1', 'HandL_2'"), std::string::npos) << e.what();
  }
}

TEST(RealAssets, EveryAssetInspects) {
  SKIP_WITHOUT_SHARED_DATA();
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kData)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    SCOPED_TRACE(entry.path().string());
    const AssetInspection a = inspect_asset(entry.path().string());
    ASSERT_FALSE(a.meshes.empty());
    for (const auto& m : a.meshes) EXPECT_TRUE(m.error.empty()) << m.error;
    const auto j = inspection_json(a);
    EXPECT_TRUE(j.contains("meshes"));
    ++files;
  }
  EXPECT_GE(files, 19u);
}

// --- a hand-made asset with the quirks the real ones lack -------------------------------------

namespace {

struct Raw {
  ojson doc;
  std::vector<uint8_t> bin;
  int view(const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t at = bin.size();
    bin.insert(bin.end(), static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + bytes);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes}});
    return int(doc["bufferViews"].size()) - 1;
  }
  int accessor(ojson a) {
    doc["accessors"].push_back(a);
    return int(doc["accessors"].size()) - 1;
  }
};

constexpr int kJoints = 6;

// Joints: a chain of 6 (node 0 with a matrix, the rest TRS); node 6, the mesh node, is a child of
// node 0 with its own transform (ignored: it is skinned). 4 vertices, 2 triangles.
std::string write_quirky_asset(const fs::path& dir) {
  Raw r;
  r.doc["asset"] = {{"version", "2.0"}};
  r.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
  r.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  r.doc["bufferViews"] = ojson::array();
  r.doc["accessors"] = ojson::array();
  ojson nodes = ojson::array();
  nodes.push_back({{"name", "j0"}, {"children", {1, 6}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, 1}}});
  for (int j = 1; j < kJoints; ++j) {
    ojson n = {{"name", "j" + std::to_string(j)}, {"translation", {0.0, 0.2, 0.0}}, {"rotation", {0.0, 0.0, 0.0998334, 0.9950042}}};
    if (j + 1 < kJoints) n["children"] = {j + 1};
    nodes.push_back(n);
  }
  nodes.push_back({{"name", "mesh"}, {"mesh", 0}, {"skin", 0}, {"translation", {5.0, 5.0, 5.0}}});
  r.doc["nodes"] = nodes;
  r.doc["scenes"] = ojson::array({ojson{{"nodes", {0}}}});
  // POSITION: SHORT normalized (KHR_mesh_quantization), vertex 3 replaced by a sparse entry.
  const int16_t pos[12] = {0, 0, 0, 32767, 0, 0, 0, 32767, 0, 0, 0, 0};
  const int pv = r.view(pos, sizeof pos);
  const uint8_t sparse_index[1] = {3};
  const int16_t sparse_value[3] = {32767, 32767, -16384};
  const int si = r.view(sparse_index, 1), sv = r.view(sparse_value, sizeof sparse_value);
  const int pa = r.accessor(
      {{"bufferView", pv},
       {"componentType", 5122},
       {"normalized", true},
       {"count", 4},
       {"type", "VEC3"},
       {"min", {0, 0, -0.5}},
       {"max", {1, 1, 0}},
       {"sparse", {{"count", 1}, {"indices", {{"bufferView", si}, {"componentType", 5121}}}, {"values", {{"bufferView", sv}}}}}});
  // Morph target: float displacement +0.2 in z on vertex 1, default weight 0.5.
  const float morph[12] = {0, 0, 0, 0, 0, 0.2f, 0, 0, 0, 0, 0, 0};
  const int ma = r.accessor({{"bufferView", r.view(morph, sizeof morph)},
                             {"componentType", 5126},
                             {"count", 4},
                             {"type", "VEC3"},
                             {"min", {0, 0, 0}},
                             {"max", {0, 0, 0.2}}});
  // Six influences per vertex: JOINTS_0/WEIGHTS_0 (UNSIGNED_BYTE normalized) + JOINTS_1/WEIGHTS_1 (float).
  // Vertex 2's weights sum to 0.5: renormalized.
  const uint8_t j0[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
  const uint8_t w0[16] = {51, 51, 51, 51, 255, 0, 0, 0, 25, 26, 25, 26, 0, 0, 0, 0};
  const uint8_t j1[16] = {4, 5, 0, 0, 4, 5, 0, 0, 4, 5, 0, 0, 4, 5, 0, 0};
  const float w1[16] = {0.1f, 0.1f, 0, 0, 0, 0, 0, 0, 0.05f, 0.05f, 0, 0, 0.5f, 0.5f, 0, 0};
  const int ja0 = r.accessor({{"bufferView", r.view(j0, 16)}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}});
  const int wa0 =
      r.accessor({{"bufferView", r.view(w0, 16)}, {"componentType", 5121}, {"normalized", true}, {"count", 4}, {"type", "VEC4"}});
  const int ja1 = r.accessor({{"bufferView", r.view(j1, 16)}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}});
  const int wa1 = r.accessor({{"bufferView", r.view(w1, sizeof w1)}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
  const uint16_t idx[6] = {0, 1, 2, 1, 3, 2};
  const int ia = r.accessor({{"bufferView", r.view(idx, sizeof idx)}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
  // Inverse bind matrices: the inverses of the joints' rest world transforms (computed by the test
  // through the loader would be circular, so bind = identity: the mesh is in world space at bind).
  std::vector<float> ibm;
  for (int j = 0; j < kJoints; ++j)
    for (int k = 0; k < 16; ++k) ibm.push_back(k % 5 == 0 ? 1.f : 0.f);
  const int ba =
      r.accessor({{"bufferView", r.view(ibm.data(), ibm.size() * 4)}, {"componentType", 5126}, {"count", kJoints}, {"type", "MAT4"}});
  r.doc["meshes"] = ojson::array({ojson{
      {"weights", {0.5}},
      {"primitives",
       ojson::array({ojson{{"attributes", {{"POSITION", pa}, {"JOINTS_0", ja0}, {"WEIGHTS_0", wa0}, {"JOINTS_1", ja1}, {"WEIGHTS_1", wa1}}},
                           {"targets", ojson::array({ojson{{"POSITION", ma}}})},
                           {"indices", ia}}})}}});
  r.doc["skins"] = ojson::array({ojson{{"joints", {0, 1, 2, 3, 4, 5}}, {"inverseBindMatrices", ba}}});
  while (r.bin.size() % 4) r.bin.push_back(0);
  r.doc["buffers"] = ojson::array({ojson{{"byteLength", r.bin.size()}}});
  fs::create_directories(dir);
  const std::string path = (dir / "quirky.glb").string();
  write_glb_atomic(path, r.doc, r.bin);
  return path;
}

}  // namespace

TEST(QuirkyAsset, QuantizedSparseMorphedSixInfluences) {
  const fs::path dir = fs::temp_directory_path() / ("tsk_real_assets_" + std::to_string(::getpid()));
  const std::string path = write_quirky_asset(dir);
  tinygltf::Model model;
  load_gltf(path, model);
  const Skeleton sk = read_skeleton(model, path);
  const MeshGeometry g = read_mesh_geometry(model, 6, path);
  ASSERT_EQ(g.vertex_count(), 4u);
  // Dequantized (SHORT / 32767), sparse vertex 3, morph (weight 0.5 × 0.2) on vertex 1.
  EXPECT_NEAR((g.positions[0] - Vec3(0, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.positions[1] - Vec3(1, 0, 0.1)).norm(), 0, 1e-7);
  EXPECT_NEAR((g.positions[2] - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.positions[3] - Vec3(1, 1, -16384.0 / 32767.0)).norm(), 0, 1e-12);
  // Influences: zeros dropped, both sets read, every vertex renormalized to 1; vertex 2 (sum 0.5) and
  // vertex 0 (51·4/255 + 0.2 = 1.0) — only vertex 2 counts as renormalized.
  EXPECT_EQ(g.influence_offset[1] - g.influence_offset[0], 6u);
  EXPECT_EQ(g.influence_offset[2] - g.influence_offset[1], 1u);
  EXPECT_EQ(g.renormalized_vertices, 1u);
  for (size_t v = 0; v < 4; ++v) {
    double s = 0;
    for (uint32_t k = g.influence_offset[v]; k < g.influence_offset[v + 1]; ++k) s += g.influence_weight[k];
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  // Morph first, then skin: at the rest pose with identity inverse binds each vertex is skinned by the
  // joints' world transforms applied to its morphed position; the mesh node's own transform is ignored.
  std::vector<Mat4> world;
  compute_world(sk, sk.rest_local, world);
  EXPECT_NEAR(world[0](0, 3), 0.5, 1e-12);  // node 0's matrix
  const std::vector<Vec3> out = world_positions(g, sk, world);
  for (size_t v = 0; v < 4; ++v) {
    Vec3 expect = Vec3::Zero();
    for (uint32_t k = g.influence_offset[v]; k < g.influence_offset[v + 1]; ++k) {
      const Mat4& m = world[g.joints[g.influence_joint[k]]];
      expect += g.influence_weight[k] * (m.block<3, 3>(0, 0) * g.positions[v] + m.block<3, 1>(0, 3));
    }
    EXPECT_NEAR((out[v] - expect).norm(), 0, 1e-12) << v;
  }
  // Vertex 1 is rigid on joint 0 (a translation by 0.5 in x): its morph shows up unrotated.
  EXPECT_NEAR((out[1] - Vec3(1.5, 0, 0.1)).norm(), 0, 1e-7);
  const AssetInspection a = inspect_asset(path);
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_EQ(a.meshes[0].max_influences, 6u);
  EXPECT_EQ(a.meshes[0].joint_sets, 2u);
  EXPECT_EQ(a.sparse_accessors, 1u);
  EXPECT_FALSE(a.meshes[0].root);
  EXPECT_EQ(a.meshes[0].morph_targets, 1u);
  EXPECT_FALSE(a.meshes[0].quantized_attributes.empty());
  fs::remove_all(dir);
}
