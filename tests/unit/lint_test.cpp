// torqueskin lint: the code table and its document, the report model and its Khronos JSON, each
// stage on hand-made inputs, the factor test on a mesh small enough to factor by hand, and the whole
// pipeline on a freshly fitted arm: clean when valid, precise when damaged, never crashing on
// truncations and byte flips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <unistd.h>

#include <tiny_gltf.h>

#include "extension/tsk_extension.h"
#include "io/gltf_load.h"
#include "issues/codes.h"
#include "lint/lint.h"
#include "lint/numeric_checks.h"
#include "lint/report.h"

namespace fs = std::filesystem;
using namespace tsk::lint;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool has(const LintOutcome& o, const std::string& code) {
  for (const Message& m : o.messages.messages())
    if (m.code == code) return true;
  return false;
}

std::string codes(const LintOutcome& o) {
  std::string s;
  for (const Message& m : o.messages.messages()) s += m.code + " " + m.pointer + ": " + m.message + "\n";
  return s;
}

// A GLB from JSON text and BIN bytes, padded as glTF requires.
std::string glb(std::string json, std::string bin) {
  while (json.size() % 4) json.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string out;
  auto put = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put(0x46546C67u);
  put(2);
  put(static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put(static_cast<uint32_t>(json.size()));
  put(0x4E4F534Au);
  out += json;
  if (!bin.empty()) {
    put(static_cast<uint32_t>(bin.size()));
    put(0x004E4942u);
    out += bin;
  }
  return out;
}

LintOutcome lint_text(const std::string& bytes, const std::string& name = "test.gltf") {
  return lint_bytes(bytes, name, "", LintOptions{false});
}

// One fitted arm for the pipeline tests, made once with the CLI.
const std::string& fitted_arm() {
  static const std::string bytes = [] {
    const fs::path dir = fs::temp_directory_path() / ("tsk_lint_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string synth = std::string(TSK_CLI) + " --quiet synth arm -o " + (dir / "arm").string();
    const std::string fit =
        std::string(TSK_CLI) + " --quiet fit " + (dir / "arm" / "manifest.json").string() + " -o " + (dir / "arm.glb").string();
    if (std::system(synth.c_str()) != 0 || std::system(fit.c_str()) != 0) return std::string();
    std::string b = read_file(dir / "arm.glb");
    fs::remove_all(dir);
    return b;
  }();
  return bytes;
}

}  // namespace

TEST(LintCodes, TableIsConsistent) {
  std::set<std::string> seen;
  for (const CodeInfo& c : code_table()) {
    EXPECT_TRUE(seen.insert(c.code).second) << "duplicate " << c.code;
    EXPECT_TRUE(std::regex_match(c.code, std::regex("[A-Z][A-Z0-9_]+"))) << c.code;
    EXPECT_GT(std::strlen(c.meaning), 10u) << c.code;
    EXPECT_GT(std::strlen(c.fix), 3u) << c.code;
    EXPECT_EQ(find_code(c.code), &c);
  }
  EXPECT_EQ(find_code("NO_SUCH_CODE"), nullptr);
  Severity s;
  EXPECT_TRUE(parse_severity("Warning", s));
  EXPECT_EQ(s, Severity::Warning);
  EXPECT_TRUE(parse_severity("3", s));
  EXPECT_EQ(s, Severity::Hint);
  EXPECT_FALSE(parse_severity("fatal", s));
}

// Every code the lint sources emit is in the table (a code missing there would be reported as an
// unregistered error, and --ignore could not name it).
TEST(LintCodes, EverySourceCodeIsRegistered) {
  const std::regex literal(
      "\"((?:GLB|ACCESSOR|BUFFER|MESH|NODE|SKIN|TSK|INVALID|TYPE|UNDEFINED|VALUE|INTEGER|ARRAY|DUPLICATE|EMPTY|UNKNOWN|"
      "UNRESOLVED|UNDECLARED|UNEXPECTED|FILE|NON)_[A-Z0-9_]+)\"");
  size_t found = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TSK_SOURCE_DIR) / "libtorqueskin/src/lint")) {
    if (entry.path().extension() != ".cpp" || entry.path().filename() == "codes.cpp") continue;
    const std::string text = read_file(entry.path());
    for (std::sregex_iterator it(text.begin(), text.end(), literal), end; it != end; ++it) {
      ++found;
      EXPECT_NE(find_code((*it)[1]), nullptr) << (*it)[1] << " in " << entry.path().filename();
    }
  }
  EXPECT_GT(found, 80u);
}

// docs/lint-codes.md documents exactly the table's codes, each with its severity.
TEST(LintCodes, DocumentMatchesTable) {
  const std::string doc = read_file(fs::path(TSK_SOURCE_DIR) / "docs/lint-codes.md");
  ASSERT_FALSE(doc.empty()) << "docs/lint-codes.md is missing";
  const std::regex row("\\| `([A-Z0-9_]+)` \\| (error|warning|info|hint) \\|");
  std::set<std::string> documented;
  for (std::sregex_iterator it(doc.begin(), doc.end(), row), end; it != end; ++it) {
    const CodeInfo* c = find_code((*it)[1]);
    EXPECT_NE(c, nullptr) << "docs/lint-codes.md documents unknown code " << (*it)[1];
    if (c) {
      EXPECT_EQ(severity_name(c->severity), (*it)[2].str()) << c->code;
    }
    documented.insert((*it)[1]);
  }
  for (const CodeInfo& c : code_table()) EXPECT_TRUE(documented.count(c.code)) << c.code << " is not in docs/lint-codes.md";
}

TEST(LintReport, CollectorBoundsEachCode) {
  Collector c;
  for (int i = 0; i < 250; ++i) c.add("ACCESSOR_INVALID_FLOAT", "/accessors/" + std::to_string(i), "x");
  c.add("TSK_UNKNOWN_PROPERTY", "/a", "y");
  EXPECT_EQ(c.messages().size(), Collector::kMaxPerCode + 1);
  EXPECT_EQ(c.dropped(), 250 - Collector::kMaxPerCode);
  EXPECT_EQ(c.errors(), 250u);  // counted even when dropped
  EXPECT_TRUE(c.has("TSK_UNKNOWN_PROPERTY"));
}

TEST(LintReport, OptionsAndKhronosShape) {
  Collector c;
  c.add("TSK_FACTOR_MISMATCH", "/nodes/0/extensions/TSK_torque_skinning/poisson/factor", "f");
  c.add("TSK_UNKNOWN_PROPERTY", "/nodes/0/extensions/TSK_torque_skinning/x", "u");
  c.add_at_offset("GLB_UNKNOWN_CHUNK_TYPE", 1234, "g");
  ReportOptions none;
  FileReport r = make_report("a.glb", "model/gltf-binary", c, none, ojson::object());
  EXPECT_EQ(r.counts[0], 1u);
  EXPECT_EQ(r.counts[1], 1u);
  EXPECT_EQ(r.counts[2], 1u);
  const ojson j = to_khronos_json(r, "v");
  EXPECT_EQ(j["uri"], "a.glb");
  EXPECT_EQ(j["mimeType"], "model/gltf-binary");
  EXPECT_EQ(j["validatorVersion"], "v");
  EXPECT_EQ(j["issues"]["numErrors"], 1);
  EXPECT_EQ(j["issues"]["truncated"], false);
  EXPECT_EQ(j["issues"]["messages"][0]["severity"], 0);
  EXPECT_EQ(j["issues"]["messages"][0]["pointer"], "/nodes/0/extensions/TSK_torque_skinning/poisson/factor");
  EXPECT_EQ(j["issues"]["messages"][2]["offset"], 1234);
  EXPECT_FALSE(j["issues"]["messages"][2].contains("pointer"));
  EXPECT_TRUE(j.contains("info"));

  ReportOptions o;
  o.overrides["TSK_FACTOR_MISMATCH"] = Severity::Warning;
  o.ignore.insert("GLB_UNKNOWN_CHUNK_TYPE");
  r = make_report("a.glb", "model/gltf-binary", c, o, ojson::object());
  EXPECT_EQ(r.all_counts[0], 0u);
  EXPECT_EQ(r.all_counts[1], 1u);
  EXPECT_EQ(r.messages.size(), 2u);

  ReportOptions only;
  only.only.insert("TSK_UNKNOWN_PROPERTY");
  r = make_report("a.glb", "model/gltf-binary", c, only, ojson::object());
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(r.messages[0].code, "TSK_UNKNOWN_PROPERTY");

  ReportOptions max;
  max.max_issues = 1;
  r = make_report("a.glb", "model/gltf-binary", c, max, ojson::object());
  EXPECT_EQ(r.messages.size(), 1u);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.all_counts[0] + r.all_counts[1] + r.all_counts[2], 3u);  // the exit status sees all

  const std::string text = to_text_lines(make_report("a.glb", "", c, none, ojson::object()));
  EXPECT_NE(text.find("a.glb: error TSK_FACTOR_MISMATCH /nodes/0/extensions/TSK_torque_skinning/poisson/factor: f\n"), std::string::npos);
  EXPECT_NE(text.find("a.glb: warning GLB_UNKNOWN_CHUNK_TYPE @1234: g\n"), std::string::npos);
}

TEST(LintReport, PointersEscapeTokens) {
  EXPECT_EQ(pointer_join("/nodes/0", "a/b~c"), "/nodes/0/a~1b~0c");
  EXPECT_EQ(pointer_join("", 3), "/3");
}

TEST(LintContainer, GlbStructure) {
  const std::string json = "{\"asset\":{\"version\":\"2.0\"}}";
  EXPECT_TRUE(has(lint_text(glb(json, ""), "a.glb"), "TSK_EXTENSION_MISSING"));
  EXPECT_TRUE(has(lint_text("", "a.glb"), "GLB_UNEXPECTED_END_OF_HEADER"));
  EXPECT_TRUE(has(lint_text("glTF\x02\0\0\0", "a.glb"), "GLB_UNEXPECTED_END_OF_HEADER"));
  EXPECT_TRUE(has(lint_text("nope", "a.glb"), "GLB_INVALID_MAGIC"));
  std::string g = glb(json, "abcd");
  g[4] = 3;
  EXPECT_TRUE(has(lint_text(g, "a.glb"), "GLB_INVALID_VERSION"));
  g = glb(json, "abcd");
  EXPECT_TRUE(has(lint_text(g + "xyzw", "a.glb"), "GLB_LENGTH_MISMATCH"));
  EXPECT_TRUE(has(lint_text(g.substr(0, g.size() - 2), "a.glb"), "GLB_UNEXPECTED_END_OF_CHUNK_DATA"));
  const LintOutcome o = lint_text(g.substr(0, g.size() - 2), "a.glb");
  for (const Message& m : o.messages.messages())
    if (m.code.rfind("GLB_", 0) == 0) {
      EXPECT_GE(m.offset, 0) << m.code;
    }
}

TEST(LintJson, SyntaxErrorsCarryLineColumnAndOffset) {
  const std::string text = "{\"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [ {,} ]\n}";
  const LintOutcome o = lint_text(text);
  ASSERT_TRUE(has(o, "INVALID_JSON")) << codes(o);
  const Message& m = o.messages.messages()[0];
  EXPECT_NE(m.message.find("line 2, column 15"), std::string::npos) << m.message;
  EXPECT_EQ(m.offset, static_cast<int64_t>(text.find("{,") + 1));
  // The same inside a GLB: the offset is into the file.
  const LintOutcome g = lint_text(glb(text, ""), "a.glb");
  ASSERT_TRUE(has(g, "INVALID_JSON"));
  EXPECT_EQ(g.messages.messages()[0].offset, static_cast<int64_t>(20 + text.find("{,") + 1));
  EXPECT_TRUE(has(lint_text("[1]"), "TYPE_MISMATCH"));
  EXPECT_TRUE(has(lint_text("{\"asset\":{\"version\":\"2.0\"},\"x\":1e400}"), "INVALID_JSON"));
  EXPECT_TRUE(has(lint_text(std::string(100, '[') + std::string(100, ']')), "INVALID_JSON"));
}

TEST(LintJson, NumbersMustBeFloat32) {
  EXPECT_TRUE(has(lint_text("{\"asset\":{\"version\":\"2.0\"},\"extras\":{\"a\":[1e39]}}"), "TSK_NUMBER_NOT_FLOAT32"));
  EXPECT_FALSE(has(lint_text("{\"asset\":{\"version\":\"2.0\"},\"extras\":{\"a\":[3.4e38, -1e-30, 18446744073709551615]}}"),
                   "TSK_NUMBER_NOT_FLOAT32"));
}

TEST(LintCore, AccessorBoundsAndFloats) {
  // One VEC3 accessor of 2 elements (24 bytes) over a 24-byte view; the second element is NaN.
  std::string bin(24, '\0');
  const float v[6] = {0, 1, 2, 3, NAN, 5};
  std::memcpy(bin.data(), v, 24);
  const std::string json =
      "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":24}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":24}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":COUNT,\"type\":\"VEC3\"OFFSET}]}";
  auto make = [&](const std::string& count, const std::string& offset) {
    std::string j = std::regex_replace(json, std::regex("COUNT"), count);
    return glb(std::regex_replace(j, std::regex("OFFSET"), offset), bin);
  };
  LintOutcome o = lint_text(make("2", ""), "a.glb");
  EXPECT_TRUE(has(o, "ACCESSOR_INVALID_FLOAT")) << codes(o);
  EXPECT_FALSE(has(o, "ACCESSOR_TOO_LONG"));
  EXPECT_TRUE(has(lint_text(make("3", ""), "a.glb"), "ACCESSOR_TOO_LONG"));
  EXPECT_TRUE(has(lint_text(make("1", ",\"byteOffset\":2"), "a.glb"), "ACCESSOR_OFFSET_ALIGNMENT"));
  EXPECT_TRUE(has(lint_text(make("4000000000", ""), "a.glb"), "ACCESSOR_TOO_LONG"));
  EXPECT_TRUE(has(lint_text(make("0", ""), "a.glb"), "VALUE_NOT_IN_RANGE"));
}

// The factor test on a fan of 4 triangles around one free vertex: L_ff = [Σ 2 a_k] = [4], L = [2].
TEST(LintNumeric, FactorTestOnAHandMadeSystem) {
  ExtensionFinding f;
  f.pointer = "/nodes/0/extensions/TSK_torque_skinning";
  f.surface_ok = f.poisson_ok = f.factor_ok = f.predictors_ok = true;
  tsk::TorqueModel& m = f.model;
  m.rest_positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};  // centre, then a square's corners
  m.representative = {0, 1, 2, 3, 4};
  m.weld_map = {0, 1, 2, 3, 4};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  m.free_vertices = {0};
  m.active_triangles = {0, 1, 2, 3};
  m.area = {0.5f, 0.5f, 0.5f, 0.5f};
  m.factor_n = 1;
  m.factor_perm = {0};
  m.factor_col_ptr = {0, 1};
  m.factor_row_index = {0};
  m.factor_values = {2.0f};
  m.feature_nodes = {1};
  m.rest_frame_inverse.clear();
  f.predictors_ok = false;  // no frames in this test
  Collector clean;
  const NumericFindings ok = check_model_numbers(f, clean);
  EXPECT_TRUE(ok.factor_checked);
  EXPECT_LT(ok.factor_residual, 1e-7);
  EXPECT_TRUE(clean.messages().empty());

  f.model.factor_values = {2.01f};  // 1 % off
  Collector bad;
  check_model_numbers(f, bad);
  ASSERT_EQ(bad.messages().size(), 1u);
  EXPECT_EQ(bad.messages()[0].code, "TSK_FACTOR_MISMATCH");

  f.model.factor_values = {2.0f};
  f.model.area[1] = 0.6f;  // the stored area no longer matches the rest triangle (nor the factor)
  Collector area;
  check_model_numbers(f, area);
  tsk::check_areas_against_rest(f.model, f.pointer, area);  // the reader's rule, extension/extension_reader.h
  EXPECT_TRUE(area.has("TSK_AREA_MISMATCH"));
  EXPECT_TRUE(area.has("TSK_FACTOR_MISMATCH"));
}

TEST(LintPipeline, FittedArmIsClean) {
  const std::string& arm = fitted_arm();
  ASSERT_FALSE(arm.empty()) << "could not synthesise and fit the arm with " << TSK_CLI;
  const LintOutcome o = lint_bytes(arm, "arm.glb", "", LintOptions{false});
  EXPECT_EQ(o.messages.errors(), 0u) << codes(o);
  EXPECT_TRUE(o.messages.messages().empty()) << codes(o);
  EXPECT_EQ(o.mime_type, "model/gltf-binary");
  const ojson& t = o.info["TSK_torque_skinning"];
  // The default formulation is chosen per asset (--formulation auto): either served one.
  EXPECT_TRUE(t["formulation"] == "rest" || t["formulation"] == "rest-linear" || t["formulation"] == "lbs-relative") << t["formulation"];
  EXPECT_GT(t["factor"]["size"].get<int>(), 0);
  EXPECT_LT(t["factor"]["relativeResidual"].get<double>(), 1e-6);
  EXPECT_LT(t["restShape"]["deviation"].get<double>(), t["restShape"]["tolerance"].get<double>());
  EXPECT_LT(t["restShape"]["restPositionsDeviation"].get<double>(), 1e-6);
}

// Damage located through the JSON chunk: a factor value scaled in the BIN chunk is caught by the
// product test alone (every structural check still passes).
TEST(LintPipeline, PerturbedFactorValueIsCaught) {
  std::string arm = fitted_arm();
  ASSERT_FALSE(arm.empty());
  uint32_t jlen;
  std::memcpy(&jlen, arm.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(arm.substr(20, jlen));
  const nlohmann::json& ext = doc["nodes"][0]["extensions"]["TSK_torque_skinning"];
  auto offset = [&](int accessor) {
    const auto& a = doc["accessors"][accessor];
    const auto& v = doc["bufferViews"][a["bufferView"].get<int>()];
    return 20 + jlen + 8 + v.value("byteOffset", 0) + a.value("byteOffset", 0);
  };
  const size_t values = offset(ext["poisson"]["factor"]["values"].get<int>());
  const size_t ptrs = offset(ext["poisson"]["factor"]["columnPointers"].get<int>());
  uint32_t first_col_end;
  std::memcpy(&first_col_end, arm.data() + ptrs + 4, 4);
  ASSERT_GE(first_col_end, 2u) << "column 0 has no off-diagonal entry";
  float x;
  std::memcpy(&x, arm.data() + values + 4, 4);  // column 0's first entry below the diagonal
  x *= 1.2f;
  std::memcpy(arm.data() + values + 4, &x, 4);
  const LintOutcome o = lint_bytes(arm, "arm.glb", "", LintOptions{false});
  EXPECT_TRUE(has(o, "TSK_FACTOR_MISMATCH")) << codes(o);
  EXPECT_EQ(o.messages.errors(), 1u) << codes(o);
}

// Lint and the loader share the extension reader: the loader throws the first error lint reports, with
// lint's pointer, message and code.
TEST(LintPipeline, LoaderThrowsWhatLintReports) {
  const std::string& arm = fitted_arm();
  ASSERT_FALSE(arm.empty());
  uint32_t jlen;
  std::memcpy(&jlen, arm.data() + 12, 4);
  nlohmann::json doc = nlohmann::json::parse(arm.substr(20, jlen));
  nlohmann::json& torque = doc["nodes"][0]["extensions"]["TSK_torque_skinning"]["torque"];
  torque["min"] = torque["max"];
  const std::string damaged = glb(doc.dump(), arm.substr(20 + jlen + 8));
  const LintOutcome o = lint_bytes(damaged, "arm.glb", "", LintOptions{false});
  ASSERT_TRUE(has(o, "TSK_TORQUE_RANGE_EMPTY")) << codes(o);
  const Message* range = nullptr;
  for (const Message& m : o.messages.messages())
    if (m.code == "TSK_TORQUE_RANGE_EMPTY") range = &m;
  EXPECT_EQ(range->pointer, "/nodes/0/extensions/TSK_torque_skinning/torque");

  const fs::path file = fs::temp_directory_path() / ("tsk_lint_loader_" + std::to_string(::getpid()) + ".glb");
  std::ofstream(file, std::ios::binary) << damaged;
  tinygltf::Model model;
  tsk::load_gltf(file.string(), model);
  try {
    tsk::read_tsk_extension(model, file.string());
    ADD_FAILURE() << "the loader accepted an empty torque range";
  } catch (const tsk::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string() + ": " + range->pointer + ": " + range->message), std::string::npos) << what;
    EXPECT_NE(what.find("TSK_TORQUE_RANGE_EMPTY"), std::string::npos) << what;
  }
  fs::remove(file);
}

// No input crashes it: every truncation and a few hundred deterministic byte flips of a valid asset.
TEST(LintPipeline, TruncationsAndByteFlipsNeverCrash) {
  const std::string& arm = fitted_arm();
  ASSERT_FALSE(arm.empty());
  for (size_t cut = 0; cut < arm.size(); cut += 1 + arm.size() / 300) {
    const LintOutcome o = lint_bytes(arm.substr(0, cut), "arm.glb", "", LintOptions{false});
    EXPECT_GT(o.messages.errors(), 0u) << "truncated at " << cut;
  }
  uint32_t state = 12345;
  for (int i = 0; i < 400; ++i) {
    std::string damaged = arm;
    state = state * 1664525u + 1013904223u;
    // Half the flips hit the JSON chunk (the first ~10 kB), half anywhere.
    const size_t at = (i % 2 ? state % damaged.size() : state % std::min<size_t>(damaged.size(), 10000));
    damaged[at] = static_cast<char>(damaged[at] ^ (1u << (state >> 29)));
    lint_bytes(damaged, "arm.glb", "", LintOptions{false});
  }
}
