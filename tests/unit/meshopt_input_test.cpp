// EXT_meshopt_compression input: the codec layer against libmeshoptimizer's own encoders (every mode
// and filter), the extension's rules, the loaders on compressed copies of samples/arm (the same mesh,
// bit for bit, as the uncompressed file), lint on a compressed fitted arm (clean, and
// TSK_MESHOPT_INVALID on damage), and hostile claims refused before anything is allocated.
#include <gtest/gtest.h>

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "io/asset_document.h"
#include "io/gltf_load.h"
#include "io/meshopt_decode.h"
#include "lint/lint.h"
#include "skeleton/gltf_read.h"
#include <torqueskin/types.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

uint32_t get32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::string make_glb(std::string text, std::string bin) {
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

// JSON and BIN of a GLB whose buffer 0 is its BIN chunk.
void split_glb(const std::string& g, json& doc, std::string& bin) {
  const uint32_t jl = get32(g, 12);
  doc = json::parse(g.substr(20, jl));
  bin = g.size() > 28 + jl ? g.substr(28 + jl, get32(g, 20 + jl)) : std::string();
}

// A meshopt-compressed copy of a GLB, written as gltfpack -cc lays it out: compressed bytes in buffer
// 0 (the BIN chunk), a uri-less fallback buffer 1 that every compressed view points at. Views with a
// byteStride are ATTRIBUTES, index views TRIANGLES, other views of a multiple of 4 bytes ATTRIBUTES of
// stride 4; the rest stay plain in buffer 0.
std::string compress_glb(const std::string& original) {
  json doc;
  std::string bin;
  split_glb(original, doc, bin);
  std::string packed;
  uint64_t fallback_length = 0;
  for (size_t vi = 0; vi < doc["bufferViews"].size(); ++vi) {
    json& v = doc["bufferViews"][vi];
    const size_t off = v.value("byteOffset", size_t(0)), len = v["byteLength"].get<size_t>();
    const std::string data = bin.substr(off, len);
    std::string mode = "ATTRIBUTES";
    size_t stride = v.value("byteStride", size_t(0));
    if (!stride && v.value("target", 0) == 34963) {
      for (const json& a : doc["accessors"])
        if (a.value("bufferView", -1) == static_cast<int>(vi)) stride = a["componentType"].get<int>() == 5125 ? 4 : 2;
      mode = (len / stride) % 3 == 0 ? "TRIANGLES" : "INDICES";
    } else if (!stride && len % 4 == 0) {
      stride = 4;
    }
    while (packed.size() % 4) packed.push_back('\0');
    if (!stride) {  // plain, in buffer 0
      v["buffer"] = 0;
      v["byteOffset"] = packed.size();
      packed += data;
      continue;
    }
    const size_t count = len / stride;
    std::vector<unsigned char> enc;
    if (mode == "ATTRIBUTES") {
      enc.resize(meshopt_encodeVertexBufferBound(count, stride));
      enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), data.data(), count, stride));
    } else {
      std::vector<uint32_t> idx(count);
      for (size_t i = 0; i < count; ++i) {
        uint32_t x = 0;
        std::memcpy(&x, data.data() + i * stride, stride);
        idx[i] = x;
      }
      size_t vertices = 1;
      for (uint32_t i : idx) vertices = std::max<size_t>(vertices, i + 1);
      if (mode == "TRIANGLES") {
        enc.resize(meshopt_encodeIndexBufferBound(count, vertices));
        enc.resize(meshopt_encodeIndexBuffer(enc.data(), enc.size(), idx.data(), count));
      } else {
        enc.resize(meshopt_encodeIndexSequenceBound(count, vertices));
        enc.resize(meshopt_encodeIndexSequence(enc.data(), enc.size(), idx.data(), count));
      }
    }
    json ext = {{"buffer", 0},   {"byteOffset", packed.size()}, {"byteLength", enc.size()}, {"byteStride", stride}, {"mode", mode},
                {"count", count}};
    packed.append(reinterpret_cast<const char*>(enc.data()), enc.size());
    while (fallback_length % 4) ++fallback_length;
    v["buffer"] = 1;
    v["byteOffset"] = fallback_length;
    fallback_length += len;
    v["extensions"]["EXT_meshopt_compression"] = ext;
  }
  doc["buffers"] =
      json::array({json{{"byteLength", (packed.size() + 3) / 4 * 4}},
                   json{{"byteLength", fallback_length}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) doc[list].push_back("EXT_meshopt_compression");
  return make_glb(doc.dump(), packed);
}

std::string arm_rig() { return read_file(fs::path(TSK_SOURCE_DIR) / "samples/arm/rig.glb"); }

tsk::MeshGeometry mesh_of(const std::string& bytes, tinygltf::Model& model) {
  tsk::load_gltf_from_memory(bytes, "test.glb", "", model);
  return tsk::read_mesh_geometry(model, tsk::skinned_mesh_nodes(model).at(0), "test.glb");
}

std::string load_error(const std::string& bytes) {
  tinygltf::Model model;
  try {
    mesh_of(bytes, model);
  } catch (const tsk::Error& e) {
    return e.what();
  }
  return {};
}

// A copy of `glb` with its JSON changed by `edit`.
template <class F>
std::string edited(const std::string& glb, F edit) {
  json doc;
  std::string bin;
  split_glb(glb, doc, bin);
  edit(doc);
  return make_glb(doc.dump(), bin);
}

bool lint_has(const tsk::lint::LintOutcome& o, const std::string& code) { return o.messages.has(code); }

std::string lint_codes(const tsk::lint::LintOutcome& o) {
  std::string s;
  for (const auto& m : o.messages.messages()) s += m.code + " " + m.pointer + ": " + m.message + "\n";
  return s;
}

}  // namespace

TEST(MeshoptDecode, AttributesRoundTripExactly) {
  std::vector<float> v(3 * 500);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.37f * static_cast<float>(i)) * 3.0f;
  std::vector<unsigned char> enc(meshopt_encodeVertexBufferBound(500, 12));
  enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), v.data(), 500, 12));
  tsk::MeshoptView mv;
  mv.byte_length = enc.size();
  mv.byte_stride = 12;
  mv.count = 500;
  std::vector<float> out(v.size());
  tsk::MeshoptProblem problem;
  ASSERT_TRUE(tsk::decode_meshopt_view(mv, enc.data(), reinterpret_cast<unsigned char*>(out.data()), problem)) << problem.message;
  EXPECT_EQ(0, std::memcmp(out.data(), v.data(), v.size() * 4));
  enc[enc.size() / 2] ^= 0x5A;  // damaged: decodes to garbage or fails, never reads outside
  tsk::decode_meshopt_view(mv, enc.data(), reinterpret_cast<unsigned char*>(out.data()), problem);
  mv.byte_length = 8;  // shorter than the tail block
  EXPECT_FALSE(tsk::decode_meshopt_view(mv, enc.data(), reinterpret_cast<unsigned char*>(out.data()), problem));
  EXPECT_NE(problem.message.find("ATTRIBUTES bitstream does not decode"), std::string::npos) << problem.message;
}

TEST(MeshoptDecode, TrianglesAndIndicesRoundTripAtBothStrides) {
  std::vector<uint32_t> idx;
  for (uint32_t t = 0; t < 300; ++t) idx.insert(idx.end(), {t, t + 1, t + 2});
  for (const bool triangles : {true, false})
    for (const size_t stride : {size_t(2), size_t(4)}) {
      std::vector<unsigned char> enc(triangles ? meshopt_encodeIndexBufferBound(idx.size(), 302)
                                               : meshopt_encodeIndexSequenceBound(idx.size(), 302));
      enc.resize(triangles ? meshopt_encodeIndexBuffer(enc.data(), enc.size(), idx.data(), idx.size())
                           : meshopt_encodeIndexSequence(enc.data(), enc.size(), idx.data(), idx.size()));
      tsk::MeshoptView mv;
      mv.mode = triangles ? tsk::MeshoptMode::Triangles : tsk::MeshoptMode::Indices;
      mv.byte_length = enc.size();
      mv.byte_stride = stride;
      mv.count = idx.size();
      std::vector<unsigned char> out(idx.size() * stride);
      tsk::MeshoptProblem problem;
      ASSERT_TRUE(tsk::decode_meshopt_view(mv, enc.data(), out.data(), problem)) << problem.message;
      std::vector<uint32_t> got(idx.size());
      for (size_t i = 0; i < idx.size(); ++i) std::memcpy(&got[i], out.data() + i * stride, stride);  // little-endian
      for (size_t i = 0; i < idx.size(); i += triangles ? 3 : 1) {
        if (!triangles) {
          ASSERT_EQ(got[i], idx[i]) << "index " << i << " stride " << stride;
          continue;
        }
        // The triangle codec keeps each triangle and its winding, not always its first corner.
        std::array<uint32_t, 3> want{idx[i], idx[i + 1], idx[i + 2]}, tri{got[i], got[i + 1], got[i + 2]};
        for (int r = 0; r < 3 && tri != want; ++r) tri = {tri[1], tri[2], tri[0]};
        ASSERT_EQ(tri, want) << "triangle " << i / 3 << " stride " << stride;
      }
    }
}

TEST(MeshoptDecode, FiltersInvertTheirEncoders) {
  const size_t n = 64;
  std::vector<float> unit(4 * n), quat(4 * n), values(4 * n);
  for (size_t i = 0; i < n; ++i) {
    const float a = 0.1f * static_cast<float>(i), b = 0.07f * static_cast<float>(i);
    const float u[3] = {std::cos(a) * std::sin(b + 0.3f), std::sin(a) * std::sin(b + 0.3f), std::cos(b + 0.3f)};
    for (int c = 0; c < 3; ++c) unit[4 * i + c] = u[c];
    unit[4 * i + 3] = 1.0f;
    const float h = 0.5f * a;
    const float q[4] = {u[0] * std::sin(h), u[1] * std::sin(h), u[2] * std::sin(h), std::cos(h)};
    for (int c = 0; c < 4; ++c) quat[4 * i + c] = q[c];
    for (int c = 0; c < 4; ++c) values[4 * i + c] = (static_cast<float>(i) - 30.0f) * 0.37f + static_cast<float>(c);
  }
  struct Case {
    tsk::MeshoptFilter filter;
    size_t stride;
    const std::vector<float>* input;
    double tolerance;
  };
  for (const Case& c : {Case{tsk::MeshoptFilter::Octahedral, 8, &unit, 1e-3}, Case{tsk::MeshoptFilter::Quaternion, 8, &quat, 1e-3},
                        Case{tsk::MeshoptFilter::Exponential, 16, &values, 1e-4}}) {
    std::vector<unsigned char> filtered(n * c.stride);
    if (c.filter == tsk::MeshoptFilter::Octahedral) meshopt_encodeFilterOct(filtered.data(), n, c.stride, 16, c.input->data());
    if (c.filter == tsk::MeshoptFilter::Quaternion) meshopt_encodeFilterQuat(filtered.data(), n, c.stride, 16, c.input->data());
    if (c.filter == tsk::MeshoptFilter::Exponential) meshopt_encodeFilterExp(filtered.data(), n, c.stride, 20, c.input->data());
    std::vector<unsigned char> enc(meshopt_encodeVertexBufferBound(n, c.stride));
    enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), filtered.data(), n, c.stride));
    tsk::MeshoptView mv;
    mv.filter = c.filter;
    mv.byte_length = enc.size();
    mv.byte_stride = c.stride;
    mv.count = n;
    std::vector<unsigned char> out(n * c.stride);
    tsk::MeshoptProblem problem;
    ASSERT_TRUE(tsk::decode_meshopt_view(mv, enc.data(), out.data(), problem)) << problem.message;
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < (c.filter == tsk::MeshoptFilter::Octahedral ? 3 : 4); ++k) {
        double got;
        if (c.filter == tsk::MeshoptFilter::Exponential) {
          float f;
          std::memcpy(&f, out.data() + i * c.stride + 4 * k, 4);
          got = f;
        } else {
          int16_t s;
          std::memcpy(&s, out.data() + i * c.stride + 2 * k, 2);
          got = s / 32767.0;
        }
        const double want = (*c.input)[4 * i + k];
        if (c.filter == tsk::MeshoptFilter::Quaternion)  // q and -q are the same rotation
          ASSERT_NEAR(std::abs(got), std::abs(want), c.tolerance) << "filter " << int(c.filter) << " element " << i;
        else
          ASSERT_NEAR(got, want, c.tolerance * std::max(1.0, std::abs(want))) << "filter " << int(c.filter) << " element " << i;
      }
  }
}

TEST(MeshoptDecode, ExtensionRulesAreChecked) {
  const json good = {
      {"byteLength", 120},
      {"extensions",
       {{"EXT_meshopt_compression", {{"buffer", 0}, {"byteLength", 60}, {"byteStride", 12}, {"count", 10}, {"mode", "ATTRIBUTES"}}}}}};
  tsk::MeshoptView mv;
  tsk::MeshoptProblem problem;
  ASSERT_TRUE(tsk::read_meshopt_view(good, 1, mv, problem)) << problem.message;
  EXPECT_EQ(mv.decoded_size(), 120u);
  EXPECT_TRUE(tsk::read_meshopt_view(nlohmann::ordered_json::parse(good.dump()), 1, mv, problem));
  struct Case {
    const char* patch;  // merged into the extension object, or into the view when it starts with "view:"
    const char* pointer;
  };
  const Case cases[] = {
      {R"({"buffer": 1})", "/extensions/EXT_meshopt_compression/buffer"},
      {R"({"buffer": -1})", "/extensions/EXT_meshopt_compression/buffer"},
      {R"({"mode": "STRIPS"})", "/extensions/EXT_meshopt_compression/mode"},
      {R"({"mode": 0})", "/extensions/EXT_meshopt_compression/mode"},
      {R"({"filter": "COLOR"})", "/extensions/EXT_meshopt_compression/filter"},
      {R"({"byteStride": 10, "count": 12})", "/extensions/EXT_meshopt_compression/byteStride"},
      {R"({"byteStride": 260})", "/extensions/EXT_meshopt_compression/byteStride"},
      {R"({"mode": "TRIANGLES", "byteStride": 4, "count": 31})", "/extensions/EXT_meshopt_compression/count"},
      {R"({"mode": "INDICES", "byteStride": 8, "count": 15})", "/extensions/EXT_meshopt_compression/byteStride"},
      {R"({"mode": "INDICES", "byteStride": 4, "count": 30, "filter": "OCTAHEDRAL"})", "/extensions/EXT_meshopt_compression/filter"},
      {R"({"filter": "QUATERNION"})", "/extensions/EXT_meshopt_compression/byteStride"},
      {R"({"filter": "OCTAHEDRAL"})", "/extensions/EXT_meshopt_compression/byteStride"},
      {R"({"count": 11})", "/byteLength"},
      {R"({"count": 0})", "/extensions/EXT_meshopt_compression/count"},
      {R"({"byteLength": 0})", "/extensions/EXT_meshopt_compression/byteLength"},
      {R"({"count": null})", "/extensions/EXT_meshopt_compression/count"},  // merge_patch: removes it
      {R"(view:{"byteStride": 16})", "/byteStride"},
  };
  for (const Case& c : cases) {
    json v = good;
    const std::string patch = c.patch;
    if (patch.rfind("view:", 0) == 0)
      v.merge_patch(json::parse(patch.substr(5)));
    else
      v["extensions"]["EXT_meshopt_compression"].merge_patch(json::parse(patch));
    EXPECT_FALSE(tsk::read_meshopt_view(v, 1, mv, problem)) << c.patch;
    EXPECT_EQ(problem.pointer, c.pointer) << c.patch << ": " << problem.message;
    EXPECT_FALSE(problem.message.empty());
  }
}

// The loader reads a compressed rig as the same mesh, bit for bit; the document loader (what fit
// writes its output from) holds the same bytes without the extension.
TEST(MeshoptLoader, CompressedRigIsTheSameMesh) {
  const std::string plain = arm_rig(), packed = compress_glb(plain);
  ASSERT_LT(packed.size(), plain.size());
  tinygltf::Model a, b;
  const tsk::MeshGeometry ga = mesh_of(plain, a), gb = mesh_of(packed, b);
  ASSERT_EQ(ga.positions.size(), gb.positions.size());
  for (size_t i = 0; i < ga.positions.size(); ++i) ASSERT_EQ(ga.positions[i], gb.positions[i]) << "vertex " << i;
  ASSERT_EQ(ga.normals.size(), gb.normals.size());
  for (size_t i = 0; i < ga.normals.size(); ++i) ASSERT_EQ(ga.normals[i], gb.normals[i]) << "normal " << i;
  // The TRIANGLES codec keeps each triangle and its winding but may rotate its corners.
  ASSERT_EQ(ga.triangles.size(), gb.triangles.size());
  for (size_t t = 0; t < ga.triangles.size(); ++t) {
    const auto& x = ga.triangles[t];
    auto y = gb.triangles[t];
    for (int r = 0; r < 3 && y != x; ++r) y = {y[1], y[2], y[0]};
    ASSERT_EQ(x, y) << "triangle " << t;
  }
  EXPECT_EQ(ga.influence_joint, gb.influence_joint);
  EXPECT_EQ(ga.influence_weight, gb.influence_weight);
  for (size_t j = 0; j < ga.inverse_bind.size(); ++j) EXPECT_EQ(ga.inverse_bind[j], gb.inverse_bind[j]);
  EXPECT_EQ(b.extensionsRequired, std::vector<std::string>{"EXT_meshopt_compression"});  // inspect reports it

  const fs::path dir = fs::temp_directory_path() / ("tsk_meshopt_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "packed.glb", std::ios::binary) << packed;
  const tsk::AssetDocument doc = tsk::load_asset_document((dir / "packed.glb").string());
  fs::remove_all(dir);
  EXPECT_EQ(doc.json.dump().find("EXT_meshopt_compression"), std::string::npos) << doc.json.dump();
  ASSERT_EQ(doc.json["buffers"].size(), 1u);
  json plain_doc;
  std::string plain_bin;
  split_glb(plain, plain_doc, plain_bin);
  ASSERT_EQ(doc.json["bufferViews"].size(), plain_doc["bufferViews"].size());
  for (size_t i = 0; i < plain_doc["bufferViews"].size(); ++i) {
    const auto& pv = plain_doc["bufferViews"][i];
    const auto& dv = doc.json["bufferViews"][i];
    const size_t len = pv["byteLength"].get<size_t>();
    ASSERT_EQ(dv["byteLength"].get<size_t>(), len);
    if (pv.value("target", 0) == 34963) continue;  // triangles rotated, compared above
    EXPECT_EQ(0, std::memcmp(doc.bin.data() + dv["byteOffset"].get<size_t>(), plain_bin.data() + pv.value("byteOffset", size_t(0)), len))
        << "bufferView " << i;
  }
}

TEST(MeshoptLoader, HostileClaimsAreRefusedWithThePointer) {
  const std::string packed = compress_glb(arm_rig());
  struct Case {
    std::function<void(json&)> edit;
    const char* expect;
  };
  const Case cases[] = {
      // A count x byteStride claim far beyond what the compressed bytes can hold.
      {[](json& d) {
         d["buffers"][1]["byteLength"] = 4000000000u;
         auto& v = d["bufferViews"][0];
         v["byteLength"] = 3900000000u;
         v["extensions"]["EXT_meshopt_compression"]["count"] =
             3900000000u / v["extensions"]["EXT_meshopt_compression"]["byteStride"].get<uint64_t>();
         v["byteLength"] = v["extensions"]["EXT_meshopt_compression"]["count"].get<uint64_t>() *
                           v["extensions"]["EXT_meshopt_compression"]["byteStride"].get<uint64_t>();
       },
       "/bufferViews/0/extensions/EXT_meshopt_compression/byteLength: "},
      {[](json& d) { d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteOffset"] = 1u << 30; },
       "/bufferViews/0/extensions/EXT_meshopt_compression/byteLength: the compressed bytes"},
      {[](json& d) { d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["count"] = 7; }, "/bufferViews/0/byteLength: is "},
      {[](json& d) { d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["buffer"] = 1; },
       "/bufferViews/0/extensions/EXT_meshopt_compression/buffer: names buffer 1, a fallback buffer"},
      {[](json& d) { d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 9; },
       "/bufferViews/0/extensions/EXT_meshopt_compression"},
      {[](json& d) { d["buffers"][1].erase("extensions"); }, "/buffers/1: has no uri"},
      {[](json& d) { d["bufferViews"][0].erase("extensions"); }, "/bufferViews/0/buffer: names buffer 1"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(edited(packed, c.edit));
    EXPECT_NE(message.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << message;
    EXPECT_EQ(message.rfind("test.glb: ", 0), 0u) << message;
  }
  // Byte flips and truncations anywhere: a tsk::Error or a mesh, never a crash (ASan builds check reads).
  for (size_t at = 20; at < packed.size(); at += 97) {
    std::string damaged = packed;
    damaged[at] = static_cast<char>(damaged[at] ^ 0xA5);
    load_error(damaged);
    load_error(packed.substr(0, at));
  }
}

// lint reads a compressed fitted asset as the validator does: the fallback buffer is fine, the
// decoded views are checked, the smoke evaluation runs through the loader; damage is TSK_MESHOPT_INVALID.
TEST(MeshoptLint, CompressedFittedArmIsCleanAndDamageIsNamed) {
  const fs::path dir = fs::temp_directory_path() / ("tsk_meshopt_lint_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fit =
      std::string(TSK_CLI) + " --quiet fit " + TSK_SOURCE_DIR + "/samples/arm/manifest.json -o " + (dir / "arm.glb").string();
  ASSERT_EQ(std::system(fit.c_str()), 0);
  const std::string fitted = read_file(dir / "arm.glb");
  fs::remove_all(dir);
  const std::string packed = compress_glb(fitted);
  const tsk::lint::LintOutcome clean = tsk::lint::lint_bytes(packed, "packed.glb", "", tsk::lint::LintOptions{false});
  EXPECT_EQ(clean.messages.errors(), 0u) << lint_codes(clean);
  EXPECT_FALSE(lint_has(clean, "BUFFER_NON_FIRST_GLB")) << lint_codes(clean);
  EXPECT_TRUE(clean.info.contains("TSK_torque_skinning")) << clean.info.dump();
  EXPECT_TRUE(clean.info["TSK_torque_skinning"].contains("restShape")) << "the smoke evaluation did not run: " << lint_codes(clean);

  const std::string broken = edited(packed, [](json& d) {
    auto& e = d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
    e["byteLength"] = 9;
  });
  const tsk::lint::LintOutcome bad = tsk::lint::lint_bytes(broken, "broken.glb", "", tsk::lint::LintOptions{false});
  EXPECT_TRUE(lint_has(bad, "TSK_MESHOPT_INVALID")) << lint_codes(bad);
  const std::string unmarked = edited(packed, [](json& d) { d["buffers"][1].erase("extensions"); });
  EXPECT_TRUE(lint_has(tsk::lint::lint_bytes(unmarked, "u.glb", "", tsk::lint::LintOptions{false}), "BUFFER_NON_FIRST_GLB"));
  for (size_t at = 20; at < packed.size(); at += 211) {  // never a crash
    std::string damaged = packed;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x3C);
    tsk::lint::lint_bytes(damaged, "d.glb", "", tsk::lint::LintOptions{false});
  }
}

// The writer's side: a document loaded from a compressed rig and saved with AssetSaveOptions::meshopt
// is compressed again (same modes, a uri-less fallback buffer, the declarations restored), smaller
// than the uncompressed save, deterministic, and reads back as the same mesh; saved without the
// option it is uncompressed as before; a remembered view that no longer fits its record stays plain.
TEST(MeshoptWrite, CompressedRigIsWrittenCompressedAgain) {
  const std::string plain = arm_rig(), packed = compress_glb(plain);
  const fs::path dir = fs::temp_directory_path() / ("tsk_meshopt_write_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "packed.glb", std::ios::binary) << packed;
  const tsk::AssetDocument doc = tsk::load_asset_document((dir / "packed.glb").string());
  ASSERT_FALSE(doc.meshopt_views.empty());
  tsk::AssetSaveOptions keep;
  keep.meshopt = true;
  const tsk::MeshoptEncodeSummary s = tsk::save_asset_document(doc, (dir / "again.glb").string(), keep);
  tsk::save_asset_document(doc, (dir / "again2.glb").string(), keep);
  tsk::save_asset_document(doc, (dir / "plain.glb").string());
  const std::string again = read_file(dir / "again.glb"), uncompressed = read_file(dir / "plain.glb");
  EXPECT_EQ(again, read_file(dir / "again2.glb"));
  EXPECT_EQ(s.views, doc.meshopt_views.size());
  EXPECT_EQ(s.left_plain, 0u);
  EXPECT_LT(again.size(), uncompressed.size());
  EXPECT_EQ(uncompressed.find("EXT_meshopt_compression"), std::string::npos);

  json out;
  std::string bin;
  split_glb(again, out, bin);
  EXPECT_EQ(out["extensionsUsed"], json::array({"EXT_meshopt_compression"}));
  EXPECT_EQ(out["extensionsRequired"], json::array({"EXT_meshopt_compression"}));
  ASSERT_EQ(out["buffers"].size(), 2u);
  EXPECT_FALSE(out["buffers"][1].contains("uri"));
  EXPECT_TRUE(tsk::is_meshopt_fallback_buffer(out["buffers"][1]));
  size_t compressed = 0;
  for (const json& v : out["bufferViews"])
    if (tsk::has_meshopt_extension(v)) {
      ++compressed;
      tsk::MeshoptView mv;
      tsk::MeshoptProblem problem;
      ASSERT_TRUE(tsk::read_meshopt_view(v, 2, mv, problem)) << problem.message;
      EXPECT_EQ(mv.filter, tsk::MeshoptFilter::None);
      EXPECT_EQ(v["buffer"], 1);
    } else {
      EXPECT_EQ(v["buffer"], 0);
    }
  EXPECT_EQ(compressed, s.views);

  // Read back: the same mesh as the document held (bit for bit: the encoder's output decodes exactly).
  tinygltf::Model a, b;
  const tsk::MeshGeometry ga = mesh_of(packed, a), gb = mesh_of(again, b);
  EXPECT_EQ(ga.positions, gb.positions);
  EXPECT_EQ(ga.normals, gb.normals);
  EXPECT_EQ(ga.triangles, gb.triangles);
  EXPECT_EQ(ga.influence_joint, gb.influence_joint);
  EXPECT_EQ(ga.influence_weight, gb.influence_weight);
  const tsk::lint::LintOutcome lint = tsk::lint::lint_bytes(again, "again.glb", "", tsk::lint::LintOptions{false});
  // A rig, not a fitted asset: TSK_EXTENSION_MISSING is its one error; the compression is fine.
  EXPECT_EQ(lint.messages.errors(), 1u) << lint_codes(lint);
  EXPECT_TRUE(lint_has(lint, "TSK_EXTENSION_MISSING")) << lint_codes(lint);
  EXPECT_FALSE(lint_has(lint, "TSK_MESHOPT_INVALID")) << lint_codes(lint);
  EXPECT_FALSE(lint_has(lint, "BUFFER_NON_FIRST_GLB")) << lint_codes(lint);

  // A writer changed a remembered view's length: that view stays plain, the rest are compressed.
  tsk::AssetDocument changed = doc;
  const size_t first = changed.meshopt_views.at(0).view;
  changed.json["bufferViews"][first]["byteLength"] = changed.json["bufferViews"][first]["byteLength"].get<size_t>() - 4;
  const tsk::MeshoptEncodeSummary c = tsk::save_asset_document(changed, (dir / "changed.glb").string(), keep);
  EXPECT_EQ(c.left_plain, 1u);
  EXPECT_EQ(c.views + 1, doc.meshopt_views.size());
  json cj;
  split_glb(read_file(dir / "changed.glb"), cj, bin);
  EXPECT_FALSE(tsk::has_meshopt_extension(cj["bufferViews"][first]));
  fs::remove_all(dir);
}
