// reattach (libtorqueskin/src/reattach): the position and triangle matching, and the whole carry-over
// on the arm sample rewritten here the way an optimiser would (vertex order reversed, triangles
// reordered with their corners rotated, the extension dropped): the re-attached model must evaluate
// like the fitted one, vertex for vertex.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/pose.h>
#include <torqueskin/reattach.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "io/asset_document.h"
#include "reattach/position_match.h"
#include "reattach/triangle_match.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("tsk_reattach_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

size_t component_bytes(int type) { return type == 5120 || type == 5121 ? 1 : type == 5122 || type == 5123 ? 2 : 4; }
size_t components(const std::string& t) { return t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : 16; }

// The byte range of a tightly packed accessor in doc.bin.
uint8_t* accessor_bytes(AssetDocument& doc, int accessor, size_t& element) {
  const ojson& a = doc.json["accessors"][accessor];
  const ojson& v = doc.json["bufferViews"][a["bufferView"].get<int>()];
  element = component_bytes(a["componentType"].get<int>()) * components(a["type"].get<std::string>());
  EXPECT_FALSE(v.contains("byteStride") && v["byteStride"].get<size_t>() != element);
  return doc.bin.data() + v.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0});
}

// Reverses the vertex order of mesh 0 (one primitive), reverses the triangle order and rotates each
// triangle's corners (what gltfpack's reindexing and cache ordering do), reverses the skin's joint
// order, and drops the extension.
void rewrite_like_an_optimiser(const std::string& in, const std::string& out) {
  AssetDocument doc = load_asset_document(in);
  ojson& prim = doc.json["meshes"][0]["primitives"][0];
  size_t n = 0;
  for (auto& [name, acc] : prim["attributes"].items()) {
    size_t element = 0;
    uint8_t* p = accessor_bytes(doc, acc.get<int>(), element);
    n = doc.json["accessors"][acc.get<int>()]["count"].get<size_t>();
    std::vector<uint8_t> copy(p, p + n * element);
    for (size_t v = 0; v < n; ++v) std::memcpy(p + v * element, copy.data() + (n - 1 - v) * element, element);
  }
  size_t element = 0;
  const int indices = prim["indices"].get<int>();
  uint8_t* p = accessor_bytes(doc, indices, element);
  const size_t count = doc.json["accessors"][indices]["count"].get<size_t>();
  auto get = [&](size_t i) -> uint32_t {
    uint32_t v = 0;
    std::memcpy(&v, p + i * element, element);
    return v;
  };
  std::vector<uint32_t> idx(count);
  for (size_t i = 0; i < count; ++i) idx[i] = get(i);
  const size_t tris = count / 3;
  for (size_t t = 0; t < tris; ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = static_cast<uint32_t>(n - 1) - idx[3 * (tris - 1 - t) + (c + 1) % 3];
      std::memcpy(p + (3 * t + c) * element, &v, element);
    }
  // The skin's joints in reverse order: the inverse bind matrices and the JOINTS_0 values follow.
  ojson& joints = doc.json["skins"][0]["joints"];
  const size_t nj = joints.size();
  std::reverse(joints.begin(), joints.end());
  size_t mat = 0;
  uint8_t* ibm = accessor_bytes(doc, doc.json["skins"][0]["inverseBindMatrices"].get<int>(), mat);
  std::vector<uint8_t> ibm_copy(ibm, ibm + nj * mat);
  for (size_t j = 0; j < nj; ++j) std::memcpy(ibm + j * mat, ibm_copy.data() + (nj - 1 - j) * mat, mat);
  size_t jelement = 0;
  const int joints_accessor = prim["attributes"]["JOINTS_0"].get<int>();
  uint8_t* jp = accessor_bytes(doc, joints_accessor, jelement);
  EXPECT_EQ(doc.json["accessors"][joints_accessor]["componentType"].get<int>(), 5121);  // UNSIGNED_BYTE
  for (size_t i = 0; i < 4 * n; ++i) jp[i] = static_cast<uint8_t>(nj - 1 - jp[i]);
  for (auto& node : doc.json["nodes"]) node.erase("extensions");
  doc.json.erase("extensionsUsed");
  save_asset_document(std::move(doc), out);
}

}  // namespace

TEST(Reattach, PositionMatchTakesTheNearestWithinTolerance) {
  const std::vector<Vec3> ref{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> q{{1.0005, 0, 0}, {0, 0, 0.0004}, {5, 5, 5}, {0.5, 0.5, 0}};
  const PositionMatch m = match_positions(ref, q, 1e-3);
  EXPECT_EQ(m.match, (std::vector<int32_t>{1, 0, PositionMatch::kNone, PositionMatch::kNone}));
  EXPECT_EQ(m.hits, (std::vector<uint32_t>{1, 1, 0}));
  EXPECT_EQ(m.ambiguous, 0u);
  EXPECT_NEAR(m.distance[0], 5e-4, 1e-12);
  // Two reference points within the tolerance of one query: counted as ambiguous.
  const PositionMatch a = match_positions({{0, 0, 0}, {0.001, 0, 0}}, {{0.0005, 0, 0}}, 1e-3);
  EXPECT_EQ(a.ambiguous, 1u);
  EXPECT_EQ(a.match[0], 0);  // the tie goes to the lower index
}

TEST(Reattach, TriangleMatchIgnoresOrderAndCornerRotation) {
  const std::vector<Triangle> model{{0, 1, 2}, {2, 1, 3}, {3, 4, 2}};
  const TriangleMatch m = match_triangles(model, {{3, 2, 1}, {1, 2, 0}, {4, 2, 3}});
  EXPECT_EQ(m.model_triangle, (std::vector<uint32_t>{1, 0, 2}));
  EXPECT_EQ(m.unmatched_new + m.unmatched_model, 0u);
  EXPECT_EQ(m.moved, 3u);
  const TriangleMatch gone = match_triangles(model, {{0, 1, 2}, {0, 1, 2}});
  EXPECT_EQ(gone.unmatched_new, 1u);
  EXPECT_EQ(gone.unmatched_model, 2u);
  EXPECT_EQ(welded_triangles({{0, 1, 2}, {0, 3, 1}}, {0, 1, 2, 0}), (std::vector<Triangle>{{0, 1, 2}}));
}

TEST(Reattach, ReversedMeshEvaluatesLikeTheFittedOne) {
  const fs::path arm = fs::path(TSK_SOURCE_DIR) / "samples" / "arm";
  const fs::path dir = scratch();
  const ExampleSet set = load_example_set((arm / "manifest.json").string());
  const TorqueModel model = fit_model(set, FitOptions{});
  const std::string fitted = (dir / "fitted.glb").string(), rewritten = (dir / "rewritten.glb").string(),
                    out = (dir / "reattached.glb").string();
  write_fitted_asset(set.manifest.rig, model, fitted);
  rewrite_like_an_optimiser(fitted, rewritten);
  EXPECT_THROW(load_fitted_asset(rewritten), Error);  // the extension is gone
  const ReattachSummary s = reattach_model(rewritten, fitted, out);
  EXPECT_FALSE(s.quantization.quantized);
  EXPECT_EQ(s.reordered_triangles, s.triangles);
  EXPECT_EQ(s.max_rest_shift, 0.0);  // float positions: the rest shape is the fitted one exactly

  FittedAsset a = load_fitted_asset(fitted), b = load_fitted_asset(out);
  const size_t n = a.geometry.vertex_count();
  ASSERT_EQ(b.geometry.vertex_count(), n);
  const std::vector<Mat4> pose = load_pose((arm / "examples" / "007.glb").string(), a.skeleton, nullptr);
  std::vector<float> pa(3 * n), na(3 * n), pb(3 * n), nb(3 * n);
  Evaluator(a.model, a.geometry, a.skeleton).evaluate(pose.data(), 20.0, pa.data(), na.data());
  Evaluator(b.model, b.geometry, b.skeleton).evaluate(pose.data(), 20.0, pb.data(), nb.data());
  double worst = 0.0, worst_normal = 0.0;
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, static_cast<double>(std::abs(pb[3 * v + c] - pa[3 * (n - 1 - v) + c])));
      worst_normal = std::max(worst_normal, static_cast<double>(std::abs(nb[3 * v + c] - na[3 * (n - 1 - v) + c])));
    }
  EXPECT_LT(worst, 1e-6 * set.limb_length());  // the same model, summed in another order
  EXPECT_LT(worst_normal, 1e-5);
  fs::remove_all(dir);
}
