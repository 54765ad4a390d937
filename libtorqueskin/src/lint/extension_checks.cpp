#include "lint/extension_checks.h"

#include <algorithm>
#include <cmath>

#include "extension/extension_reader.h"

namespace tsk::lint {

namespace {

constexpr const char* kName = "TSK_torque_skinning";

// The reader's view of the asset: the raw JSON as check_core found it, the accessors as GltfData
// checked them (their problems already reported with the validator's codes).
class LintHost : public ExtensionHost {
 public:
  LintHost(const json& doc, const GltfData& data, const CoreFacts& facts) : doc_(doc), data_(data), facts_(facts) {}
  size_t node_count() const override { return facts_.node_count; }
  int64_t node_mesh(int64_t node) const override { return facts_.node_mesh[static_cast<size_t>(node)]; }
  int64_t node_skin(int64_t node) const override { return facts_.node_skin[static_cast<size_t>(node)]; }
  bool node_has(int64_t node, const char* key) const override { return doc_["nodes"][static_cast<size_t>(node)].contains(key); }
  size_t skin_count() const override { return facts_.skin_joints.size(); }
  const std::vector<int64_t>* skin_joints(int64_t skin) const override {
    const auto& j = facts_.skin_joints[static_cast<size_t>(skin)];
    return j.empty() ? nullptr : &j;
  }
  int64_t mesh_vertex_count(int64_t mesh) const override { return facts_.meshes[static_cast<size_t>(mesh)].vertex_count; }
  bool mesh_not_triangles(int64_t mesh) const override {
    const MeshFacts& m = facts_.meshes[static_cast<size_t>(mesh)];
    return m.ok && !m.triangles_only;
  }
  size_t accessor_count() const override { return data_.accessor_count(); }
  const ExtensionAccessor* accessor(int64_t index) const override {
    const AccessorDesc* a = data_.accessor(index);
    if (!a) return nullptr;
    ExtensionAccessor& e = cache_;
    e.valid = a->components && a->component_type;
    e.component_type = a->component_type;
    e.type = a->type;
    e.count = a->count;
    e.normalized = a->normalized;
    e.sparse = a->sparse;
    e.view_has_stride = a->view_has_stride;
    e.view_has_target = a->view_has_target;
    e.usable = a->usable;
    return &e;
  }
  bool read_uints(int64_t index, std::vector<uint32_t>& out) const override { return data_.read_uints(index, out); }
  bool read_doubles(int64_t index, std::vector<double>& out) const override { return data_.read_doubles(index, out); }
  bool numbers_prechecked() const override { return true; }  // check_float32_numbers, GltfData's float scan

 private:
  const json& doc_;
  const GltfData& data_;
  const CoreFacts& facts_;
  mutable ExtensionAccessor cache_;
};

// The cross-check of the weld against the mesh: glTF vertices welded together share a bind position
// (the mesh unchanged since the fit).
void check_weld_positions(const json& doc, const GltfData& data, const CoreFacts& facts, const ExtensionFinding& f, Collector& report) {
  const TorqueModel& m = f.model;
  const int64_t mesh = facts.node_mesh[static_cast<size_t>(f.node)];
  const json& node = doc["nodes"][static_cast<size_t>(f.node)];
  std::vector<double> bind;
  if (!f.weld_ok || mesh < 0 || !mesh_bind_positions(doc, data, facts, mesh, node.contains("weights") ? &node["weights"] : nullptr, bind) ||
      bind.size() != 3 * m.weld_map.size())
    return;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t k = 0; k < bind.size(); ++k) {
    lo[k % 3] = std::min(lo[k % 3], bind[k]);
    hi[k % 3] = std::max(hi[k % 3], bind[k]);
  }
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  for (size_t v = 0; v < m.weld_map.size(); ++v) {
    const size_t r = m.representative[m.weld_map[v]];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (bind[3 * v + k] - bind[3 * r + k]) * (bind[3 * v + k] - bind[3 * r + k]);
    if (std::sqrt(d2) > kWeldTolerance * diag) {
      report.add("TSK_WELD_POSITION_MISMATCH", pointer_join(pointer_join(f.pointer, "surface"), "weldMap"),
                 "glTF vertex " + std::to_string(v) + " is welded to vertex " + std::to_string(m.weld_map[v]) + " but lies " +
                     std::to_string(std::sqrt(d2)) + " from its representative (glTF vertex " + std::to_string(r) +
                     "); the mesh was edited after fitting.");
      return;
    }
  }
}

// TSK_torque_skinning anywhere but in a node's extensions.
void find_misplaced(const json& v, const std::string& ptr, Collector& report) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      const std::string p = pointer_join(ptr, it.key());
      if (it.key() == "extensions" && it.value().is_object()) {
        for (auto e = it.value().begin(); e != it.value().end(); ++e) {
          if (e.key() == kName)
            report.add("UNEXPECTED_EXTENSION_OBJECT", pointer_join(p, e.key()),
                       "Unexpected location for this extension: TSK_torque_skinning belongs on a node.");
          find_misplaced(e.value(), pointer_join(p, e.key()), report);
        }
      } else {
        find_misplaced(it.value(), p, report);
      }
    }
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) find_misplaced(v[i], pointer_join(ptr, i), report);
  }
}

}  // namespace

std::vector<ExtensionFinding> check_extension(const json& doc, const GltfData& data, const CoreFacts& facts, Collector& report) {
  std::vector<ExtensionFinding> found;
  const Props props(report);
  const LintHost host(doc, data, facts);
  // Placement: only a node's own extensions object may hold it.
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (it.key() == "nodes" && it.value().is_array()) {
      for (size_t i = 0; i < it.value().size(); ++i) {
        const json& node = it.value()[i];
        if (!node.is_object()) continue;
        for (auto f = node.begin(); f != node.end(); ++f) {
          const std::string p = pointer_join(pointer_join("/nodes", i), f.key());
          if (f.key() == "extensions" && f.value().is_object()) {
            for (auto e = f.value().begin(); e != f.value().end(); ++e)
              if (e.key() != kName) find_misplaced(e.value(), pointer_join(p, e.key()), report);
          } else {
            find_misplaced(f.value(), p, report);
          }
        }
      }
    } else {
      // The root's own "extensions" object is an "extensions" key one level up: wrap it.
      if (it.key() == "extensions")
        find_misplaced(json{{"extensions", it.value()}}, "", report);
      else
        find_misplaced(it.value(), pointer_join("", it.key()), report);
    }
  }
  std::vector<int64_t> nodes;
  for (size_t i = 0; i < facts.node_count; ++i) {
    const json& n = doc["nodes"][i];
    if (n.is_object() && n.contains("extensions") && n["extensions"].is_object() && n["extensions"].contains(kName))
      nodes.push_back(static_cast<int64_t>(i));
  }
  if (nodes.empty()) {
    report.add("TSK_EXTENSION_MISSING", doc.contains("nodes") ? "/nodes" : "",
               "No node carries TSK_torque_skinning: this is not a fitted asset (run `torqueskin fit`).");
    return found;
  }
  if (nodes.size() > 1)
    report.add("TSK_EXTENSION_MULTIPLE",
               pointer_join(pointer_join(pointer_join("/nodes", static_cast<size_t>(nodes[1])), "extensions"), kName),
               std::to_string(nodes.size()) + " nodes carry TSK_torque_skinning; torqueskin's commands read an asset with one.");
  // Declaration.
  bool declared = false;
  if (const json* used = props.array(doc, "", "extensionsUsed", false))
    for (const json& u : *used) declared = declared || (u.is_string() && u.get<std::string>() == kName);
  if (const json* required = props.array(doc, "", "extensionsRequired", false))
    for (size_t i = 0; i < required->size(); ++i)
      if ((*required)[i].is_string() && (*required)[i].get<std::string>() == kName)
        report.add("TSK_EXTENSION_REQUIRED", pointer_join("/extensionsRequired", i),
                   "TSK_torque_skinning is required, so loaders without it refuse the asset although its plain skin is a valid fallback.");
  for (int64_t n : nodes) {
    ExtensionFinding f;
    f.node = n;
    f.pointer = pointer_join(pointer_join(pointer_join("/nodes", static_cast<size_t>(n)), "extensions"), kName);
    if (!declared) report.add("UNDECLARED_EXTENSION", f.pointer, "Extension was not declared in extensionsUsed.");
    static_cast<ExtensionRead&>(f) = read_extension(doc["nodes"][static_cast<size_t>(n)]["extensions"][kName], f.pointer, n, host, report);
    check_weld_positions(doc, data, facts, f, report);
    found.push_back(std::move(f));
  }
  return found;
}

}  // namespace tsk::lint
