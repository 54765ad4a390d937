#include "lint/core_skin_checks.h"

#include "io/accessor.h"
#include "lint/draco_checks.h"
#include "skeleton/morph_weights.h"

#include <Eigen/Core>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace tsk::lint {

namespace {

// The threshold of the validator this project checks against (npm gltf-validator 2.0.0-dev.3.10):
// the float32 sum of a vertex's distinct non-zero weights may differ from 1 by 2e-7 per weight.
constexpr double kUnitSumThresholdPerWeight = 2e-7;
// |q| − 1 beyond this is NODE_ROTATION_NON_UNIT (the validator's vec4 unit threshold is looser).
constexpr double kUnitQuaternionTolerance = 1e-5;

std::string format_name(const AccessorDesc& a) {
  const char* name = gltf_component_name(a.component_type);
  // 5124 (tinygltf's INT, not glTF's) has always printed as an empty name.
  std::string ct = name ? name : a.component_type == 5124 ? "" : std::to_string(a.component_type);
  return "{" + std::string(a.normalized ? "normalized " : "") + ct + ", " + a.type + "}";
}

bool numbers_array(const Props& props, const json& node, const std::string& ptr, const char* key, size_t length, std::vector<double>& out) {
  const json* v = props.array(node, ptr, key, false);
  if (!v) return false;
  const std::string p = pointer_join(ptr, key);
  if (v->size() != length) {
    props.report().add("ARRAY_LENGTH_NOT_IN_LIST", p,
                       "Invalid array length " + std::to_string(v->size()) + ". Valid lengths are: (" + std::to_string(length) + ").");
    return false;
  }
  out.resize(length);
  bool ok = true;
  for (size_t i = 0; i < length; ++i) ok = props.as_number((*v)[i], pointer_join(p, i), out[i]) && ok;
  return ok;
}

void check_nodes(const json& doc, const Props& props, CoreFacts& f, size_t mesh_count, size_t skin_count) {
  IssueSink& report = props.report();
  const json* nodes = props.array(doc, "", "nodes", false);
  if (!nodes) return;
  const size_t n = nodes->size();
  f.node_count = n;
  f.parent.assign(n, -1);
  f.node_mesh.assign(n, -1);
  f.node_skin.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    const std::string ptr = pointer_join("/nodes", i);
    const json& node = (*nodes)[i];
    if (!node.is_object()) {
      props.mismatch(node, ptr, "object");
      f.hierarchy_ok = false;
      continue;
    }
    int64_t v;
    if (props.index(node, ptr, "mesh", false, mesh_count, v)) f.node_mesh[i] = v;
    if (props.index(node, ptr, "skin", false, skin_count, v)) f.node_skin[i] = v;
    if (const json* children = props.array(node, ptr, "children", false)) {
      const std::string cp = pointer_join(ptr, "children");
      for (size_t k = 0; k < children->size(); ++k) {
        int64_t c;
        const std::string p = pointer_join(cp, k);
        if (!props.as_integer((*children)[k], p, c)) {
          f.hierarchy_ok = false;
          continue;
        }
        if (c < 0 || static_cast<size_t>(c) >= n) {
          report.add("UNRESOLVED_REFERENCE", p,
                     "Unresolved reference: " + std::to_string(c) + " (there are " + std::to_string(n) + " nodes).");
          f.hierarchy_ok = false;
        } else if (f.parent[c] != -1 || static_cast<size_t>(c) == i) {
          report.add(static_cast<size_t>(c) == i ? "NODE_LOOP" : "NODE_PARENT_OVERRIDE", p,
                     static_cast<size_t>(c) == i ? "Node is a part of a node loop (it is its own child)."
                                                 : "Value overrides parent of node " + std::to_string(c) + ".");
          f.hierarchy_ok = false;
        } else {
          f.parent[c] = static_cast<int64_t>(i);
        }
      }
    } else if (node.contains("children")) {
      f.hierarchy_ok = false;
    }
    std::vector<double> m, t, r, s;
    const bool has_matrix = node.contains("matrix");
    if (has_matrix) numbers_array(props, node, ptr, "matrix", 16, m);
    if (node.contains("translation")) numbers_array(props, node, ptr, "translation", 3, t);
    if (node.contains("rotation") && numbers_array(props, node, ptr, "rotation", 4, r)) {
      const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
      if (std::abs(len - 1.0) > kUnitQuaternionTolerance)
        report.add("NODE_ROTATION_NON_UNIT", pointer_join(ptr, "rotation"),
                   "Rotation quaternion must be normalized (its length is " + std::to_string(len) + ").");
    }
    if (node.contains("scale")) numbers_array(props, node, ptr, "scale", 3, s);
    if (has_matrix && (node.contains("translation") || node.contains("rotation") || node.contains("scale")))
      report.add("NODE_MATRIX_TRS", ptr,
                 "A node can have either a matrix or any combination of translation/rotation/scale (TRS) properties.");
  }
  // A node that no walk from a root reaches sits on a cycle.
  if (f.hierarchy_ok) {
    std::vector<char> reached(n, 0);
    std::vector<std::vector<size_t>> kids(n);
    for (size_t i = 0; i < n; ++i)
      if (f.parent[i] >= 0) kids[static_cast<size_t>(f.parent[i])].push_back(i);
    std::vector<size_t> stack;
    for (size_t i = 0; i < n; ++i)
      if (f.parent[i] < 0) stack.push_back(i);
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      reached[v] = 1;
      for (size_t c : kids[v]) stack.push_back(c);
    }
    for (size_t i = 0; i < n; ++i)
      if (!reached[i]) {
        report.add("NODE_LOOP", pointer_join("/nodes", i), "Node is a part of a node loop.");
        f.hierarchy_ok = false;
      }
  }
}

bool position_format_ok(const AccessorDesc& a, bool quantized) {
  if (a.type != "VEC3") return false;
  if (a.component_type == kFloat && !a.normalized) return true;
  return quantized && a.component_type != kUnsignedInt && a.component_type != kFloat;
}

// A primitive's attribute accessors that resolve, by semantic.
std::map<std::string, int64_t> resolved_attributes(const json& attrs, const std::string& aptr, const GltfData& data, const Props& props) {
  IssueSink& report = props.report();
  std::map<std::string, int64_t> acc;
  for (auto it = attrs.begin(); it != attrs.end(); ++it) {
    int64_t a;
    const std::string p = pointer_join(aptr, it.key());
    if (!props.as_integer(it.value(), p, a)) continue;
    if (!data.accessor(a)) {
      report.add("UNRESOLVED_REFERENCE", p,
                 "Unresolved reference: " + std::to_string(a) + " (there are " + std::to_string(data.accessor_count()) + " accessors).");
      continue;
    }
    acc[it.key()] = a;
  }
  return acc;
}

// Formats and counts of the attribute accessors; returns their common count (-1 when none is readable).
int64_t check_attribute_formats(const std::map<std::string, int64_t>& acc, const std::string& aptr, const GltfData& data, IssueSink& report,
                                bool quantized) {
  int64_t count = -1;
  bool counts_equal = true;
  for (const auto& [name, a] : acc) {
    const AccessorDesc& d = *data.accessor(a);
    if (!d.components) {  // its own problems are reported on it; its use here is wrong as well
      if (name == "POSITION" || name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0)
        report.add("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", pointer_join(aptr, name),
                   "Accessor " + std::to_string(a) + " is invalid (see /accessors/" + std::to_string(a) + ").");
      continue;
    }
    if (count < 0)
      count = static_cast<int64_t>(d.count);
    else if (count != static_cast<int64_t>(d.count))
      counts_equal = false;
    bool ok = true;
    const char* want = nullptr;
    if (name == "POSITION") {
      ok = position_format_ok(d, quantized);
      want = "{FLOAT, VEC3}";
    } else if (name.rfind("JOINTS_", 0) == 0) {
      ok = d.type == "VEC4" && !d.normalized && (d.component_type == kUnsignedByte || d.component_type == kUnsignedShort);
      want = "{UNSIGNED_BYTE, VEC4}, {UNSIGNED_SHORT, VEC4}";
    } else if (name.rfind("WEIGHTS_", 0) == 0) {
      ok = d.type == "VEC4" && ((d.component_type == kFloat && !d.normalized) ||
                                (d.normalized && (d.component_type == kUnsignedByte || d.component_type == kUnsignedShort)));
      want = "{FLOAT, VEC4}, {normalized UNSIGNED_BYTE, VEC4}, {normalized UNSIGNED_SHORT, VEC4}";
    }
    if (!ok)
      report.add("MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT", pointer_join(aptr, name),
                 "Invalid accessor format '" + format_name(d) + "' for this attribute semantic. Must be one of (" + want + ").");
  }
  if (!counts_equal)
    report.add("MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT", aptr, "All accessors of the same primitive must have the same count.");
  return count;
}

// JOINTS_n and WEIGHTS_n pairs; the mesh is skinned only where every primitive has set 0.
void check_joint_weight_sets(const std::map<std::string, int64_t>& acc, const std::string& aptr, IssueSink& report, MeshFacts& mf) {
  std::set<std::string> sets;
  for (const auto& [name, a] : acc) {
    (void)a;
    if (name.rfind("JOINTS_", 0) == 0) sets.insert(name.substr(7)), mf.any_joints = true;
    if (name.rfind("WEIGHTS_", 0) == 0) sets.insert(name.substr(8));
  }
  for (const std::string& s : sets)
    if (!acc.count("JOINTS_" + s) || !acc.count("WEIGHTS_" + s))
      report.add("MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH", aptr,
                 "Number of JOINTS attribute semantics must match number of WEIGHTS (set " + s + " is not a pair).");
  if (!acc.count("JOINTS_0") || !acc.count("WEIGHTS_0")) mf.skinned = false;
}

// Indices: their format and range, and the primitive's triangles (of the index count, else the vertex count).
void check_primitive_indices(const json& prim, const std::string& pptr, int64_t mode, int64_t count, bool draco, const GltfData& data,
                             const Props& props, MeshFacts& mf) {
  IssueSink& report = props.report();
  int64_t ind = -1;
  if (props.index(prim, pptr, "indices", false, data.accessor_count(), ind)) {
    const AccessorDesc& d = *data.accessor(ind);
    const std::string ip = pointer_join(pptr, "indices");
    if (!d.components || d.type != "SCALAR" || d.normalized ||
        (d.component_type != kUnsignedByte && d.component_type != kUnsignedShort && d.component_type != kUnsignedInt)) {
      report.add("MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT", ip,
                 "Invalid indices accessor format '" + format_name(d) +
                     "'. Must be one of ('{UNSIGNED_BYTE, SCALAR}', '{UNSIGNED_SHORT, SCALAR}', '{UNSIGNED_INT, SCALAR}').");
    } else if (d.components) {
      const int64_t n = static_cast<int64_t>(d.count);
      mf.triangle_count += mode == 4 ? n / 3 : (mode == 5 || mode == 6) ? std::max<int64_t>(0, n - 2) : 0;
      std::vector<uint32_t> idx;
      if (!draco && count >= 0 && data.read_uints(ind, idx)) {
        for (size_t k = 0; k < idx.size(); ++k)
          if (static_cast<int64_t>(idx[k]) >= count) {
            report.add("ACCESSOR_INDEX_OOB", ip,
                       "Indices accessor element at index " + std::to_string(k) + " has vertex index " + std::to_string(idx[k]) +
                           " that exceeds number of available vertices " + std::to_string(count) + ".");
          }
      }
    }
  } else if (!prim.contains("indices") && count >= 0) {
    mf.triangle_count += mode == 4 ? count / 3 : (mode == 5 || mode == 6) ? std::max<int64_t>(0, count - 2) : 0;
  } else if (prim.contains("indices")) {
    mf.ok = false;
  }
}

// Morph targets: objects whose POSITION resolves and has the base POSITION's count (`position`, -1 when none).
void check_morph_targets(const json& prim, const std::string& pptr, int64_t position, const GltfData& data, const Props& props,
                         MeshFacts& mf) {
  IssueSink& report = props.report();
  if (const json* targets = props.array(prim, pptr, "targets", false)) {
    for (size_t t = 0; t < targets->size(); ++t) {
      const json& target = (*targets)[t];
      const std::string tp = pointer_join(pointer_join(pptr, "targets"), t);
      if (!target.is_object()) {
        props.mismatch(target, tp, "object");
        mf.ok = false;
        continue;
      }
      int64_t a;
      if (target.contains("POSITION")) {
        if (!props.index(target, tp, "POSITION", false, data.accessor_count(), a)) {
          mf.ok = false;
        } else if (position >= 0 && data.accessor(a)->components && data.accessor(a)->count != data.accessor(position)->count) {
          report.add("MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", pointer_join(tp, "POSITION"),
                     "Base accessor has different count.");
          mf.ok = false;
        }
      }
    }
  }
}

// One primitive of a mesh: its mode, Draco, attributes, joint/weight sets, indices and morph targets;
// `vertices` (the mesh's running POSITION count) becomes -1 when unknown.
void check_primitive(const json& prim, const std::string& pptr, const GltfData& data, const Props& props, bool quantized, MeshFacts& mf,
                     int64_t& vertices) {
  IssueSink& report = props.report();
  if (!prim.is_object()) {
    props.mismatch(prim, pptr, "object");
    mf.ok = false;
    mf.positions.push_back(-1);
    return;
  }
  int64_t mode = 4;
  if (prim.contains("mode") && !props.integer(prim, pptr, "mode", false, mode, 0, 6)) mf.ok = false;
  if (mode < 4) mf.triangles_only = false;
  const bool draco =
      prim.contains("extensions") && prim["extensions"].is_object() && prim["extensions"].contains("KHR_draco_mesh_compression");
  if (draco) {
    mf.draco = true;
    report.add("TSK_DRACO_NOT_CHECKED", pptr, "The primitive is Draco-compressed: its vertex data is checked by the loader only.");
  }
  const json* attrs = props.object(prim, pptr, "attributes", true);
  if (!attrs) {
    mf.ok = false;
    mf.positions.push_back(-1);
    return;
  }
  const std::string aptr = pointer_join(pptr, "attributes");
  const std::map<std::string, int64_t> acc = resolved_attributes(*attrs, aptr, data, props);
  const int64_t count = check_attribute_formats(acc, aptr, data, report, quantized);
  uint64_t draco_points = 0;
  if (draco) {
    const DracoFacts df = check_draco_primitive(prim, pptr, acc, data, report);
    mf.ok = mf.ok && df.ok;
    draco_points = df.points;  // what the loader makes the accessors' counts
    if (!df.ok) vertices = -1;
  }
  auto pos = acc.find("POSITION");
  mf.positions.push_back(pos == acc.end() ? -1 : pos->second);
  if (pos == acc.end()) {
    if (!attrs->contains("POSITION")) report.add("MESH_PRIMITIVE_NO_POSITION", aptr, "No POSITION attribute found.");
    vertices = -1;
    mf.ok = false;
  } else if (vertices >= 0) {
    vertices += static_cast<int64_t>(draco ? draco_points : data.accessor(pos->second)->count);
  }
  check_joint_weight_sets(acc, aptr, report, mf);
  check_primitive_indices(prim, pptr, mode, count, draco, data, props, mf);
  check_morph_targets(prim, pptr, pos == acc.end() ? -1 : pos->second, data, props, mf);
}

void check_meshes(const json& doc, const GltfData& data, const Props& props, CoreFacts& f, bool quantized) {
  IssueSink& report = props.report();
  const json* meshes = props.array(doc, "", "meshes", false);
  if (!meshes) return;
  f.meshes.resize(meshes->size());
  for (size_t mi = 0; mi < meshes->size(); ++mi) {
    const std::string mptr = pointer_join("/meshes", mi);
    const json& mesh = (*meshes)[mi];
    MeshFacts& mf = f.meshes[mi];
    if (!mesh.is_object()) {
      props.mismatch(mesh, mptr, "object");
      continue;
    }
    const json* prims = props.array(mesh, mptr, "primitives", true);
    if (!prims) continue;
    if (prims->empty()) {
      report.add("EMPTY_ENTITY", pointer_join(mptr, "primitives"), "Entity cannot be empty.");
      continue;
    }
    mf.ok = true;
    mf.skinned = true;
    int64_t vertices = 0;
    for (size_t pi = 0; pi < prims->size(); ++pi)
      check_primitive((*prims)[pi], pointer_join(pointer_join(mptr, "primitives"), pi), data, props, quantized, mf, vertices);
    mf.vertex_count = vertices;
  }
}

bool invertible(const double* m) {
  Eigen::Matrix4d a;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a(r, c) = m[4 * c + r];
  if (!a.allFinite()) return true;  // reported as ACCESSOR_INVALID_FLOAT
  const Eigen::Vector4d sv = Eigen::JacobiSVD<Eigen::Matrix4d>(a).singularValues();
  return sv[0] > 0 && sv[3] > 1e-9 * sv[0];
}

void check_skins(const json& doc, const GltfData& data, const Props& props, CoreFacts& f) {
  IssueSink& report = props.report();
  const json* skins = props.array(doc, "", "skins", false);
  if (!skins) return;
  f.skin_joints.resize(skins->size());
  for (size_t si = 0; si < skins->size(); ++si) {
    const std::string sptr = pointer_join("/skins", si);
    const json& skin = (*skins)[si];
    if (!skin.is_object()) {
      props.mismatch(skin, sptr, "object");
      continue;
    }
    const json* joints = props.array(skin, sptr, "joints", true);
    std::vector<int64_t> js;
    bool ok = joints != nullptr;
    if (joints) {
      const std::string jp = pointer_join(sptr, "joints");
      if (joints->empty()) {
        report.add("EMPTY_ENTITY", jp, "Entity cannot be empty.");
        ok = false;
      }
      std::set<int64_t> seen;
      for (size_t k = 0; k < joints->size(); ++k) {
        int64_t j;
        const std::string p = pointer_join(jp, k);
        if (!props.as_integer((*joints)[k], p, j)) {
          ok = false;
          continue;
        }
        if (j < 0 || static_cast<size_t>(j) >= f.node_count) {
          report.add("UNRESOLVED_REFERENCE", p,
                     "Unresolved reference: " + std::to_string(j) + " (there are " + std::to_string(f.node_count) + " nodes).");
          ok = false;
        } else if (!seen.insert(j).second) {
          report.add("DUPLICATE_ELEMENTS", p, "Duplicate element: joint node " + std::to_string(j) + ".");
          ok = false;
        }
        js.push_back(j);
      }
    }
    int64_t skeleton;
    if (skin.contains("skeleton")) props.index(skin, sptr, "skeleton", false, f.node_count, skeleton);
    int64_t ibm;
    if (props.index(skin, sptr, "inverseBindMatrices", false, data.accessor_count(), ibm)) {
      const AccessorDesc& d = *data.accessor(ibm);
      const std::string ip = pointer_join(sptr, "inverseBindMatrices");
      if (!d.components || d.type != "MAT4" || d.component_type != kFloat || d.normalized) {
        report.add("SKIN_IBM_INVALID_FORMAT", ip,
                   "Invalid IBM accessor format '" + format_name(d) + "'. Must be one of ('{FLOAT, MAT4}').");
        ok = false;
      } else if (d.components && joints && d.count != joints->size()) {
        report.add("INVALID_IBM_ACCESSOR_COUNT", ip,
                   "Accessor of count " + std::to_string(joints->size()) + " expected. Found " + std::to_string(d.count) + ".");
        ok = false;
      } else if (d.components) {
        std::vector<double> m;
        if (data.read_doubles(ibm, m))
          for (size_t k = 0; k < d.count; ++k)
            if (!invertible(&m[16 * k])) {
              report.add("TSK_IBM_NOT_INVERTIBLE", ip,
                         "Inverse bind matrix " + std::to_string(k) + " (joint " + std::to_string(k) + ") is singular or nearly so.");
              ok = false;
            }
      }
    } else if (skin.contains("inverseBindMatrices")) {
      ok = false;
    }
    if (ok && f.hierarchy_ok && !js.empty()) {
      auto root = [&](int64_t v) {
        while (f.parent[static_cast<size_t>(v)] >= 0) v = f.parent[static_cast<size_t>(v)];
        return v;
      };
      const int64_t r0 = root(js[0]);
      for (int64_t j : js)
        if (root(j) != r0) {
          report.add("SKIN_NO_COMMON_ROOT", pointer_join(sptr, "joints"), "Joints do not have a common root.");
          break;
        }
    }
    if (ok) f.skin_joints[si] = js;
  }
}

// The validator's influence checks, vertex by vertex over all JOINTS_n/WEIGHTS_n sets.
void check_influences(const json& doc, const GltfData& data, const Props& props, const CoreFacts& f) {
  IssueSink& report = props.report();
  const json& meshes = doc["meshes"];
  for (size_t mi = 0; mi < f.meshes.size(); ++mi) {
    const MeshFacts& mf = f.meshes[mi];
    if (!mf.ok || !mf.any_joints) continue;
    int64_t max_joints = -1, limiting_skin = -1;
    for (size_t n = 0; n < f.node_count; ++n)
      if (f.node_mesh[n] == static_cast<int64_t>(mi) && f.node_skin[n] >= 0) {
        const auto& js = f.skin_joints[static_cast<size_t>(f.node_skin[n])];
        if (!js.empty() && (max_joints < 0 || static_cast<int64_t>(js.size()) < max_joints)) {
          max_joints = static_cast<int64_t>(js.size());
          limiting_skin = f.node_skin[n];
        }
      }
    if (max_joints < 1) continue;
    const json& prims = meshes[mi]["primitives"];
    for (size_t pi = 0; pi < prims.size(); ++pi) {
      const json& prim = prims[pi];
      if (prim.contains("extensions") && prim["extensions"].is_object() && prim["extensions"].contains("KHR_draco_mesh_compression"))
        continue;
      const json& attrs = prim["attributes"];
      const int64_t pos = mf.positions[pi];
      if (pos < 0 || !data.accessor(pos)->components) continue;
      const uint64_t nv = data.accessor(pos)->count;
      std::vector<std::vector<uint32_t>> js;
      std::vector<std::vector<double>> ws;
      bool readable = true;
      for (int set = 0;; ++set) {
        const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
        if (!attrs.contains(jn) || !attrs.contains(wn)) break;
        const json& jv = attrs[jn];
        const json& wv = attrs[wn];
        if (!jv.is_number_integer() || !wv.is_number_integer()) {
          readable = false;
          break;
        }
        const int64_t ja = jv.get<int64_t>(), wa = wv.get<int64_t>();
        const AccessorDesc* jd = data.accessor(ja);
        const AccessorDesc* wd = data.accessor(wa);
        js.emplace_back();
        ws.emplace_back();
        if (!jd || !wd || jd->count != nv || wd->count != nv || jd->components != 4 || wd->components != 4 ||
            !data.read_uints(ja, js.back()) || !data.read_doubles(wa, ws.back())) {
          readable = false;
          break;
        }
      }
      if (!readable || js.empty()) continue;
      const std::string aptr = pointer_join(pointer_join(pointer_join(pointer_join("/meshes", mi), "primitives"), pi), "attributes");
      std::set<uint32_t> used;
      for (uint64_t v = 0; v < nv; ++v) {
        float sum = 0.f;
        used.clear();
        for (size_t c = 0; c < 4; ++c)
          for (size_t s = 0; s < js.size(); ++s) {
            const uint32_t j = js[s][4 * v + c];
            const double w = ws[s][4 * v + c];
            const uint64_t element = 4 * v + c;
            if (static_cast<int64_t>(j) > max_joints - 1) {
              report.add("ACCESSOR_JOINTS_INDEX_OOB", pointer_join(aptr, "JOINTS_" + std::to_string(s)),
                         "Joints accessor element at index " + std::to_string(element) + " (component index " + std::to_string(c) +
                             ") has value " + std::to_string(j) + " that is greater than the maximum joint index (" +
                             std::to_string(max_joints - 1) + ") set by skin " + std::to_string(limiting_skin) + ".");
              continue;
            }
            if (w != 0) {
              bool unique = used.insert(j).second;
              if (!unique)
                report.add("ACCESSOR_JOINTS_INDEX_DUPLICATE", pointer_join(aptr, "JOINTS_" + std::to_string(s)),
                           "Joints accessor element at index " + std::to_string(element) + " (component index " + std::to_string(c) +
                               ") has value " + std::to_string(j) + " that is already in use for the vertex.");
              if (w < 0)
                report.add("ACCESSOR_WEIGHTS_NEGATIVE", pointer_join(aptr, "WEIGHTS_" + std::to_string(s)),
                           "Weights accessor element at index " + std::to_string(element) + " (component index " + std::to_string(c) +
                               ") has negative value " + std::to_string(w) + ".");
              else if (unique)
                sum = static_cast<float>(sum + w);  // the validator keeps the sum in float32
            } else if (j != 0) {
              report.add("ACCESSOR_JOINTS_USED_ZERO_WEIGHT", pointer_join(aptr, "JOINTS_" + std::to_string(s)),
                         "Joints accessor element at index " + std::to_string(element) + " (component index " + std::to_string(c) +
                             ") is used with zero weight but has non-zero value (" + std::to_string(j) + ").");
            }
          }
        if (std::abs(static_cast<double>(sum) - 1.0) > kUnitSumThresholdPerWeight * static_cast<double>(used.size())) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(sum));
          report.add("ACCESSOR_WEIGHTS_NON_NORMALIZED", pointer_join(aptr, "WEIGHTS_0"),
                     "Weights accessor elements (at indices " + std::to_string(4 * v) + ".." + std::to_string(4 * v + 3) +
                         ") have non-normalized sum: " + buf + ".");
        }
      }
    }
  }
}

}  // namespace

CoreFacts check_core(const json& doc, const GltfData& data, Collector& report) {
  Props props(report);
  CoreFacts f;
  if (const json* asset = props.object(doc, "", "asset", true)) {
    std::string version;
    if (props.string(*asset, "/asset", "version", true, version) && version.substr(0, 2) != "2.")
      report.add("UNKNOWN_ASSET_MAJOR_VERSION", "/asset/version", "Unknown glTF major asset version: " + version + ".");
  }
  bool quantized = false;
  if (const json* used = props.array(doc, "", "extensionsUsed", false))
    for (const json& e : *used) quantized = quantized || (e.is_string() && e.get<std::string>() == "KHR_mesh_quantization");
  const json* meshes = doc.contains("meshes") && doc["meshes"].is_array() ? &doc["meshes"] : nullptr;
  const json* skins = doc.contains("skins") && doc["skins"].is_array() ? &doc["skins"] : nullptr;
  check_meshes(doc, data, props, f, quantized);
  check_nodes(doc, props, f, meshes ? meshes->size() : 0, skins ? skins->size() : 0);
  check_skins(doc, data, props, f);
  for (size_t n = 0; n < f.node_count; ++n) {
    if (f.node_mesh[n] < 0) continue;
    const MeshFacts& mf = f.meshes[static_cast<size_t>(f.node_mesh[n])];
    if (!mf.ok) continue;
    if (f.node_skin[n] >= 0 && !mf.skinned)
      report.add("NODE_SKIN_WITH_NON_SKINNED_MESH", pointer_join("/nodes", n), "Node has skin defined, but mesh has no joints data.");
    if (f.node_skin[n] < 0 && mf.any_joints && !doc["nodes"][n].contains("skin"))
      report.add("NODE_SKINNED_MESH_WITHOUT_SKIN", pointer_join("/nodes", n), "Node uses skinned mesh, but has no skin defined.");
  }
  check_influences(doc, data, props, f);
  return f;
}

bool mesh_bind_positions(const json& doc, const GltfData& data, const CoreFacts& facts, int64_t mesh, const json* node_weights,
                         std::vector<double>& out) {
  out.clear();
  if (mesh < 0 || static_cast<size_t>(mesh) >= facts.meshes.size() || !facts.meshes[mesh].ok || facts.meshes[mesh].draco) return false;
  const json& m = doc["meshes"][static_cast<size_t>(mesh)];
  // The loader's rule and reading (skeleton/morph_weights.h), so its weld check agrees with this one.
  const std::vector<double> from_node = morph_weights_from_json(node_weights);
  const std::vector<double> from_mesh = morph_weights_from_json(m.contains("weights") ? &m["weights"] : nullptr);
  const std::vector<double>& weights = instance_morph_weights(from_node, from_mesh);
  const json& prims = m["primitives"];
  for (size_t p = 0; p < prims.size(); ++p) {
    std::vector<double> pos;
    if (!data.read_doubles(facts.meshes[mesh].positions[p], pos) || data.accessor(facts.meshes[mesh].positions[p])->components != 3)
      return false;
    const json* targets = prims[p].contains("targets") && prims[p]["targets"].is_array() ? &prims[p]["targets"] : nullptr;
    for (size_t t = 0; targets && t < targets->size() && t < weights.size(); ++t) {
      if (weights[t] == 0.0 || !(*targets)[t].is_object() || !(*targets)[t].contains("POSITION")) continue;
      const json& a = (*targets)[t]["POSITION"];
      std::vector<double> d;
      if (!a.is_number_integer() || !data.read_doubles(a.get<int64_t>(), d) || d.size() != pos.size()) return false;
      for (size_t k = 0; k < pos.size(); ++k) pos[k] += weights[t] * d[k];
    }
    out.insert(out.end(), pos.begin(), pos.end());
  }
  return true;
}

}  // namespace tsk::lint
