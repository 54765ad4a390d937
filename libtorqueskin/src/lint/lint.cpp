#include "lint/lint.h"

#include <torqueskin/types.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lint/accessor_data.h"
#include "lint/core_skin_checks.h"
#include "lint/extension_checks.h"
#include "lint/glb_container.h"
#include "lint/json_checks.h"
#include "lint/numeric_checks.h"
#include "lint/resource_uris.h"
#include "lint/animation_checks.h"
#include "lint/smoke_evaluation.h"

namespace tsk::lint {

namespace {

bool ends_with_glb(const std::string& name) {
  if (name.size() < 4) return false;
  std::string e = name.substr(name.size() - 4);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".glb";
}

const json* find(const json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

// The validator's `info` fields that can be told from checked data.
ojson core_info(const json& doc, const CoreFacts& facts, const GltfData& data) {
  ojson info = ojson::object();
  if (const json* asset = find(doc, "asset")) {
    if (const json* v = find(*asset, "version"); v && v->is_string()) info["version"] = v->get<std::string>();
    if (const json* g = find(*asset, "generator"); g && g->is_string()) info["generator"] = g->get<std::string>();
  }
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    ojson list = ojson::array();
    if (const json* l = find(doc, key); l && l->is_array())
      for (const json& e : *l)
        if (e.is_string()) list.push_back(e.get<std::string>());
    if (!list.empty()) info[key] = list;
  }
  int64_t vertices = 0, triangles = 0, draws = 0;
  bool morph = false;
  if (const json* meshes = find(doc, "meshes"); meshes && meshes->is_array())
    for (const json& m : *meshes)
      if (const json* p = find(m, "primitives"); p && p->is_array()) {
        draws += static_cast<int64_t>(p->size());
        for (const json& prim : *p) morph = morph || find(prim, "targets");
      }
  for (const MeshFacts& m : facts.meshes) {
    vertices += std::max<int64_t>(0, m.vertex_count);
    triangles += m.triangle_count;
  }
  info["hasSkins"] = !facts.skin_joints.empty();
  info["hasMorphTargets"] = morph;
  info["drawCallCount"] = draws;
  info["totalVertexCount"] = vertices;
  info["totalTriangleCount"] = triangles;
  info["bufferBytes"] = data.buffer_bytes();
  return info;
}

ojson model_info(const json& doc, const ExtensionFinding& f, const CoreFacts& facts, const NumericFindings& numbers,
                 const SmokeResult& smoke) {
  const TorqueModel& m = f.model;
  ojson t = ojson::object();
  t["node"] = f.node;
  t["formulation"] = formulation_name(m.formulation);
  t["weldedVertices"] = m.welded_count();
  t["gltfVertices"] = m.gltf_vertex_count;
  t["triangles"] = m.triangles.size();
  t["activeTriangles"] = m.active_triangles.size();
  t["freeVertices"] = m.free_vertices.size();
  const size_t skin = m.skin >= 0 && static_cast<size_t>(m.skin) < facts.skin_joints.size() ? static_cast<size_t>(m.skin) : SIZE_MAX;
  t["skinJoints"] = skin == SIZE_MAX ? 0 : facts.skin_joints[skin].size();
  t["featureJoints"] = m.feature_nodes.size();
  std::string joint_name;
  if (m.torque_node >= 0 && static_cast<size_t>(m.torque_node) < facts.node_count)
    if (const json* n = find(doc["nodes"][static_cast<size_t>(m.torque_node)], "name"); n && n->is_string())
      joint_name = n->get<std::string>();
  auto node_name = [&](int node) {
    if (node >= 0 && static_cast<size_t>(node) < facts.node_count)
      if (const json* n = find(doc["nodes"][static_cast<size_t>(node)], "name"); n && n->is_string()) return n->get<std::string>();
    return std::string();
  };
  if (m.several_channels()) {
    json channels = json::array();
    for (const TorqueChannel& c : m.channels)
      channels.push_back({{"joint", c.node},
                          {"jointName", node_name(c.node)},
                          {"min", c.min},
                          {"max", c.max},
                          {"unit", c.unit},
                          {"triangles", c.triangles.size()}});
    t["torques"] = channels;
  } else {
    t["torque"] = {
        {"joint", m.torque_node}, {"jointName", joint_name}, {"min", m.torque_min}, {"max", m.torque_max}, {"unit", m.torque_unit}};
  }
  t["factor"] = {{"size", m.factor_n}, {"nonZeros", m.factor_values.size()}};
  if (numbers.factor_checked) t["factor"]["relativeResidual"] = numbers.factor_residual;
  if (smoke.ran)
    t["restShape"] = {{"deviation", smoke.rest_shape_deviation},
                      {"tolerance", kRestShapeTolerance},
                      {"restPositionsDeviation", smoke.rest_positions_deviation},
                      {"bboxDiagonal", smoke.diagonal}};
  return t;
}

}  // namespace

LintOutcome lint_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir, const LintOptions& options) {
  LintOutcome out;
  Collector& report = out.messages;
  const Container container = read_container(bytes, ends_with_glb(name), report);
  out.mime_type = container.is_glb || ends_with_glb(name) ? "model/gltf-binary" : "model/gltf+json";
  out.info["fileBytes"] = bytes.size();
  if (!container.ok) return out;
  json doc;
  if (!parse_document(container.json, container.json_offset, doc, report)) return out;
  check_float32_numbers(doc, report);
  const GltfData data(doc, container, base_dir, options.allow_external, report);
  check_image_uris(doc, base_dir, options.allow_external, report);
  const CoreFacts facts = check_core(doc, data, report);
  const std::vector<ExtensionFinding> findings = check_extension(doc, data, facts, report);
  check_animations(doc, data, findings, report);
  std::vector<NumericFindings> numbers;
  for (const ExtensionFinding& f : findings) numbers.push_back(check_model_numbers(f, report));
  std::vector<SmokeResult> smoke(findings.size());
  if (!findings.empty()) {
    if (report.errors() == 0) {
      for (size_t i = 0; i < findings.size(); ++i)
        smoke[i] = smoke_evaluate(bytes, name, base_dir, options.allow_external, findings[i], report);
    } else {
      report.add("TSK_CHECKS_SKIPPED", findings[0].pointer,
                 "torqueskin's loaders and the smoke evaluation did not run because of the errors above.");
    }
  }
  ojson info = core_info(doc, facts, data);
  info["fileBytes"] = bytes.size();
  if (!findings.empty()) {
    ojson models = ojson::array();
    for (size_t i = 0; i < findings.size(); ++i) models.push_back(model_info(doc, findings[i], facts, numbers[i], smoke[i]));
    info["TSK_torque_skinning"] = findings.size() == 1 ? models[0] : models;
  }
  out.info = std::move(info);
  return out;
}

LintOutcome lint_file(const std::string& path, const LintOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a readable file (check the path)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": reading failed");
  return lint_bytes(ss.str(), path, fs::path(path).parent_path().string(), options);
}

}  // namespace tsk::lint
