#include "extension/extension_reader.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>

#include "model/deformation_gradient.h"
#include "issues/json_props.h"

namespace tsk {

namespace {

using lint::json;
using lint::pointer_join;
using lint::Props;

enum : int { kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126 };
constexpr uint64_t kAny = UINT64_MAX;  // count not derivable (its source is broken: reported there)
constexpr double kFloat32Max = 3.4028234663852886e38;

const char* ct_name(int ct) {
  switch (ct) {
    case kUnsignedByte: return "UNSIGNED_BYTE";
    case kUnsignedShort: return "UNSIGNED_SHORT";
    case kUnsignedInt: return "UNSIGNED_INT";
    case kFloat: return "FLOAT";
    case kByte: return "BYTE";
    case kShort: return "SHORT";
    default: return "invalid";
  }
}

bool contains(const std::vector<int64_t>& v, int64_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }
bool contains_int(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// The reading state of one extension object: its JSON helpers, the asset, the sink, the result.
struct Reader {
  const ExtensionHost& host;
  IssueSink& sink;
  Props props;
  const std::string& ptr;  // of the extension object
  ExtensionRead& out;
  TorqueModel& m;
  int64_t skin = -1;
  const std::vector<int64_t>* skin_joints = nullptr;  // of the extension's skin, when known
  int64_t joints = -1;                                // feature joints, when features/ are valid
  int64_t layout = 0;                                 // the layout version (1, or 2 with several torque channels)

  void unknown_properties(const json& obj, const std::string& p, std::initializer_list<const char*> known) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = it.key() == "extensions" || it.key() == "extras";
      for (const char* k : known) ok = ok || it.key() == k;
      if (!ok)
        sink.add("TSK_UNKNOWN_PROPERTY", pointer_join(p, it.key()),
                 "Property '" + it.key() + "' is not part of TSK_torque_skinning layout version " + std::to_string(layout) +
                     "; readers ignore it.");
    }
  }

  // An accessor property: the index resolves, the format is the layout's, the count is the one the
  // rest of the data implies.
  bool resolve(const json& obj, const std::string& p0, const char* key, int ct, const char* type, uint64_t expected, const std::string& why,
               int64_t& index) const {
    if (!props.index(obj, p0, key, true, host.accessor_count(), index)) return false;
    const std::string p = pointer_join(p0, key);
    const ExtensionAccessor& a = *host.accessor(index);
    if (!a.valid) {
      sink.add("TSK_ACCESSOR_INVALID_FORMAT", p,
               "Accessor " + std::to_string(index) + " is invalid (see /accessors/" + std::to_string(index) + "); the layout requires " +
                   ct_name(ct) + " " + type + ".");
      return false;
    }
    if (a.component_type != ct || a.type != type || a.normalized || a.sparse) {
      sink.add("TSK_ACCESSOR_INVALID_FORMAT", p,
               "Accessor " + std::to_string(index) + " is " + (a.normalized ? "normalized " : "") + (a.sparse ? "sparse " : "") +
                   ct_name(a.component_type) + " " + a.type + "; the layout requires " + ct_name(ct) + " " + type +
                   ", neither normalized nor sparse.");
      return false;
    }
    if (a.view_has_stride || a.view_has_target)
      sink.add("TSK_ACCESSOR_INVALID_FORMAT", p,
               "Accessor " + std::to_string(index) + "'s bufferView has " + (a.view_has_stride ? "byteStride" : "target") +
                   "; the extension's data is tightly packed non-vertex data (neither byteStride nor target).");
    if (expected != kAny && a.count != expected) {
      sink.add("TSK_ACCESSOR_COUNT_MISMATCH", p,
               "Accessor " + std::to_string(index) + " has count " + std::to_string(a.count) + "; expected " + std::to_string(expected) +
                   " (" + why + ").");
      return false;
    }
    return a.usable;
  }
  bool uints(const json& obj, const std::string& p, const char* key, int ct, uint64_t expected, const std::string& why,
             std::vector<uint32_t>& v) const {
    int64_t index;
    return resolve(obj, p, key, ct, "SCALAR", expected, why, index) && host.read_uints(index, v);
  }
  bool floats(const json& obj, const std::string& p, const char* key, const char* type, uint64_t expected, const std::string& why,
              std::vector<float>& v) const {
    int64_t index;
    std::vector<double> d;
    if (!resolve(obj, p, key, kFloat, type, expected, why, index) || !host.read_doubles(index, d)) return false;
    v.assign(d.begin(), d.end());
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        // lint reports ACCESSOR_INVALID_FLOAT on the accessor itself.
        if (!host.numbers_prechecked())
          sink.add("ACCESSOR_INVALID_FLOAT", pointer_join(p, key),
                   "Element " + std::to_string(i) + " of accessor " + std::to_string(index) + " is NaN or infinite.");
        return false;
      }
    return true;
  }

  // A strictly ascending list of values below `limit`; reports the first offender.
  bool ascending_below(const std::vector<uint32_t>& v, uint64_t limit, const std::string& p, const std::string& what) const {
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] >= limit) {
        sink.add(
            "TSK_INDEX_OUT_OF_RANGE", p,
            "Element " + std::to_string(i) + " is " + std::to_string(v[i]) + ", not a " + what + " (< " + std::to_string(limit) + ").");
        return false;
      }
      if (i && v[i] <= v[i - 1]) {
        sink.add("TSK_NOT_ASCENDING", p,
                 "Element " + std::to_string(i) + " (" + std::to_string(v[i]) + ") is not greater than element " + std::to_string(i - 1) +
                     " (" + std::to_string(v[i - 1]) + "); the list must be strictly ascending.");
        return false;
      }
    }
    return true;
  }

  bool version(const json& e);
  bool header(const json& e, int64_t node);
  bool torque(const json& e);
  // The optional current torque `value` of a torque object: a number inside [min, max] (checked
  // when the range itself was read).
  bool current_torque(const json& t, const std::string& tp, bool range_ok, double min, double max, std::optional<double>& value);
  bool features(const json& e);
  bool blend(const json& e);
  bool blend_into(const json& obj, const std::string& p0, std::vector<double>& rotation, std::vector<double>& scale);
  bool torques(const json& e);
  bool channel_data(const json& e, uint64_t A, int64_t F);
  void surface(const json& e, int64_t node);
  void poisson(const json& e);
  void factor(const json& poisson, const std::string& pp, uint64_t N);
  void predictors(const json& e);
  bool frames(const json& pred, const std::string& pp, uint64_t A);
};

// The layout version: nothing else is read unless it is this torqueskin's (1, or 2: several torque channels).
bool Reader::version(const json& e) {
  int64_t version = 0;
  if (!props.integer(e, ptr, "version", true, version, std::numeric_limits<int64_t>::min())) return false;
  if (version != TorqueModel::kVersion && version != TorqueModel::kChannelsVersion) {
    sink.add("TSK_VERSION_UNSUPPORTED", pointer_join(ptr, "version"),
             "Layout version " + std::to_string(version) + " is not supported (this torqueskin reads versions " +
                 std::to_string(TorqueModel::kVersion) + " and " + std::to_string(TorqueModel::kChannelsVersion) +
                 "); nothing else was checked.");
    return false;
  }
  layout = version;
  if (layout == TorqueModel::kVersion)
    unknown_properties(e, ptr, {"version", "formulation", "skin", "torque", "features", "blend", "surface", "poisson", "predictors"});
  else
    unknown_properties(e, ptr, {"version", "formulation", "skin", "torques", "features", "surface", "poisson", "predictors"});
  return true;
}

// The formulation, and placement: the skinned (triangle) mesh node, and its skin.
bool Reader::header(const json& e, int64_t node) {
  bool ok = true;
  std::string formulation;
  if (props.string(e, ptr, "formulation", true, formulation)) {
    if (!formulation_from_name(formulation, m.formulation)) {
      sink.add("TSK_FORMULATION_UNSUPPORTED", pointer_join(ptr, "formulation"),
               "formulation is \"" + formulation + "\"; it must be \"lbs-relative\", \"rest\", \"rest-linear\" or \"paper\".");
      ok = false;
    }
  } else {
    ok = false;
  }
  if (ok && layout == TorqueModel::kChannelsVersion && m.formulation != Formulation::RestLinear) {
    sink.add("TSK_CHANNELS_NEED_REST_LINEAR", pointer_join(ptr, "formulation"),
             "formulation is \"" + formulation + "\"; layout version 2 (several torque channels) combines the channels' rows linearly, " +
                 "which only \"rest-linear\" defines.");
    ok = false;
  }
  const int64_t node_mesh = host.node_mesh(node), node_skin = host.node_skin(node);
  const bool no_mesh = node_mesh < 0 && !host.node_has(node, "mesh"), no_skin = node_skin < 0 && !host.node_has(node, "skin");
  if (no_mesh || no_skin) {
    sink.add("TSK_NOT_ON_SKINNED_MESH", ptr,
             std::string("The extension's node has no ") + (no_mesh ? "mesh" : "skin") +
                 "; it belongs on the skinned mesh node it was fitted for.");
    ok = false;
  }
  if (node_mesh >= 0 && host.mesh_not_triangles(node_mesh)) {
    sink.add("TSK_MESH_NOT_TRIANGLES", pointer_join(pointer_join("/meshes", static_cast<size_t>(node_mesh)), "primitives"),
             "The fitted mesh has a primitive whose mode is not TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN.");
    ok = false;
  }
  if (props.index(e, ptr, "skin", true, host.skin_count(), skin)) {
    m.skin = static_cast<int>(skin);
    if (node_skin >= 0 && skin != node_skin) {
      sink.add("TSK_SKIN_MISMATCH", pointer_join(ptr, "skin"),
               "The extension names skin " + std::to_string(skin) + ", the node uses skin " + std::to_string(node_skin) + ".");
      ok = false;
    }
    skin_joints = host.skin_joints(skin);
  } else {
    ok = false;
  }
  return ok;
}

bool Reader::torque(const json& e) {
  const json* torque = props.object(e, ptr, "torque", true);
  if (!torque) return false;
  const std::string tp = pointer_join(ptr, "torque");
  unknown_properties(*torque, tp, {"joint", "min", "max", "unit", "value"});
  int64_t joint;
  bool ok = props.index(*torque, tp, "joint", true, host.node_count(), joint);
  if (ok) {
    m.torque_node = static_cast<int>(joint);
    if (skin_joints && !contains(*skin_joints, joint)) {
      sink.add("TSK_TORQUE_JOINT_NOT_IN_SKIN", pointer_join(tp, "joint"),
               "Node " + std::to_string(joint) + " is not a joint of skin " + std::to_string(skin) + ".");
      ok = false;
    }
  }
  const bool lo = props.number(*torque, tp, "min", true, m.torque_min);
  const bool hi = props.number(*torque, tp, "max", true, m.torque_max);
  if (lo && hi && !(m.torque_min < m.torque_max)) {
    sink.add("TSK_TORQUE_RANGE_EMPTY", tp,
             "min (" + std::to_string(m.torque_min) + ") must be smaller than max (" + std::to_string(m.torque_max) + ").");
    ok = false;
  }
  if (torque->contains("unit") && !props.string(*torque, tp, "unit", false, m.torque_unit)) ok = false;
  if (!current_torque(*torque, tp, lo && hi, m.torque_min, m.torque_max, m.torque_value)) ok = false;
  return ok && lo && hi;
}

bool Reader::current_torque(const json& t, const std::string& tp, bool range_ok, double min, double max, std::optional<double>& value) {
  if (!t.contains("value")) return true;
  double v = 0.0;
  if (!props.number(t, tp, "value", false, v)) return false;
  value = v;
  if (range_ok && (v < min || v > max)) {
    sink.add(
        "TSK_TORQUE_VALUE_RANGE", pointer_join(tp, "value"),
        "value (" + std::to_string(v) + ") is outside the channel's range [" + std::to_string(min) + ", " + std::to_string(max) + "].");
    return false;
  }
  return true;
}

bool Reader::features(const json& e) {
  const json* features = props.object(e, ptr, "features", true);
  if (!features) return false;
  const std::string fp = pointer_join(ptr, "features");
  unknown_properties(*features, fp, {"terms", "joints", "restRotations"});
  std::string terms;
  bool terms_ok = props.string(*features, fp, "terms", true, terms);
  if (terms_ok && terms != "quadratic") {
    sink.add("TSK_FEATURE_TERMS_UNSUPPORTED", pointer_join(fp, "terms"),
             "features.terms is \"" + terms + "\"; layout version 1 defines only \"quadratic\".");
    terms_ok = false;
  }
  const json* js = props.array(*features, fp, "joints", true);
  const json* rots = props.array(*features, fp, "restRotations", true);
  bool ok = js && rots && terms_ok;
  if (js && js->empty()) {
    sink.add("EMPTY_ENTITY", pointer_join(fp, "joints"), "Entity cannot be empty: a model has at least one feature joint.");
    ok = false;
  }
  if (js && rots && js->size() != rots->size()) {
    sink.add("TSK_ARRAY_LENGTH_INVALID", pointer_join(fp, "restRotations"),
             "restRotations has " + std::to_string(rots->size()) + " entries, joints " + std::to_string(js->size()) + "; they must match.");
    ok = false;
  }
  std::set<int64_t> seen;
  bool in_skin = true;
  for (size_t i = 0; js && i < js->size(); ++i) {
    int64_t j;
    const std::string p = pointer_join(pointer_join(fp, "joints"), i);
    if (!props.as_integer((*js)[i], p, j)) {
      ok = false;
    } else if (j < 0 || static_cast<size_t>(j) >= host.node_count()) {
      sink.add("UNRESOLVED_REFERENCE", p,
               "Unresolved reference: " + std::to_string(j) + " (there are " + std::to_string(host.node_count()) + " nodes).");
      ok = false;
    } else if (!seen.insert(j).second) {
      sink.add("DUPLICATE_ELEMENTS", p, "Duplicate element: feature joint " + std::to_string(j) + ".");
      ok = false;
    } else {
      if (skin_joints && !contains(*skin_joints, j)) {
        sink.add("TSK_FEATURE_JOINT_NOT_IN_SKIN", p, "Node " + std::to_string(j) + " is not a joint of skin " + std::to_string(skin) + ".");
        in_skin = false;  // the count of joints still holds for the predictors
      }
      m.feature_nodes.push_back(static_cast<int>(j));
    }
  }
  for (size_t i = 0; rots && i < rots->size(); ++i) {
    const json& q = (*rots)[i];
    const std::string p = pointer_join(pointer_join(fp, "restRotations"), i);
    if (!q.is_array()) {
      props.mismatch(q, p, "array");
      ok = false;
      continue;
    }
    if (q.size() != 4) {
      sink.add("ARRAY_LENGTH_NOT_IN_LIST", p,
               "Invalid array length " + std::to_string(q.size()) + ". Valid lengths are: (4): a quaternion [x, y, z, w].");
      ok = false;
      continue;
    }
    double v[4];
    bool numbers = true;
    for (int k = 0; k < 4; ++k) numbers = props.as_number(q[k], pointer_join(p, k), v[k]) && numbers;
    if (!numbers) {
      ok = false;
      continue;
    }
    double norm2 = 0;
    bool in_range = true;
    for (int k = 0; k < 4; ++k) {
      v[k] = static_cast<float>(v[k]);  // stored as float32: check what a reader gets
      norm2 += v[k] * v[k];
      in_range = in_range && v[k] >= -1.0 && v[k] <= 1.0;
    }
    if (!in_range || std::abs(std::sqrt(norm2) - 1.0) > kUnitQuaternionTolerance) {
      sink.add("TSK_QUATERNION_NOT_UNIT", p,
               "The rest rotation has length " + std::to_string(std::sqrt(norm2)) + "; it must be a unit quaternion (within 1e-5).");
      ok = false;
      continue;
    }
    m.feature_rest_rotation.push_back(Quat(v[3], v[0], v[1], v[2]));
  }
  if (ok) joints = static_cast<int64_t>(m.feature_nodes.size());
  return ok && in_skin;
}

// The blend polynomials: 1 to 4 float32 coefficients each.
bool Reader::blend(const json& e) { return blend_into(e, ptr, m.rotation_blend, m.scale_blend); }

bool Reader::blend_into(const json& obj, const std::string& p0, std::vector<double>& rotation, std::vector<double>& scale) {
  const json* blend = props.object(obj, p0, "blend", true);
  if (!blend) return false;
  const std::string bp = pointer_join(p0, "blend");
  unknown_properties(*blend, bp, {"rotation", "scaleShear"});
  bool ok = true;
  for (const char* key : {"rotation", "scaleShear"}) {
    const json* coeffs = props.array(*blend, bp, key, true);
    if (!coeffs) {
      ok = false;
      continue;
    }
    const std::string p = pointer_join(bp, key);
    if (coeffs->empty() || coeffs->size() > 4) {
      sink.add("TSK_ARRAY_LENGTH_INVALID", p,
               "The polynomial has " + std::to_string(coeffs->size()) + " coefficients; it must have 1 to 4 (degree 0 to 3).");
      ok = false;
    }
    std::vector<double>& out_c = std::string(key) == "rotation" ? rotation : scale;
    for (size_t i = 0; i < coeffs->size(); ++i) {
      double v;
      if (!props.as_number((*coeffs)[i], pointer_join(p, i), v)) {
        ok = false;
      } else if (std::abs(v) > kFloat32Max) {
        // lint reports every such number of the document (TSK_NUMBER_NOT_FLOAT32).
        if (!host.numbers_prechecked())
          sink.add("TSK_NUMBER_NOT_FLOAT32", pointer_join(p, i),
                   "Value " + (*coeffs)[i].dump() + " is outside the float32 range; runtimes read it as Infinity.");
        ok = false;
      } else {
        out_c.push_back(v);
      }
    }
  }
  return ok;
}

// surface/: the weld, the rest positions, the welded triangles.
void Reader::surface(const json& e, int64_t node) {
  const json* surface = props.object(e, ptr, "surface", true);
  if (!surface) return;
  const std::string sp = pointer_join(ptr, "surface");
  unknown_properties(*surface, sp, {"vertexCount", "weldMap", "representatives", "restPositions", "triangles"});
  int64_t W = 0;
  const bool w_ok = props.integer(*surface, sp, "vertexCount", true, W, 3, UINT32_MAX);
  const int64_t mesh = host.node_mesh(node);
  const int64_t mesh_vertices = mesh >= 0 ? host.mesh_vertex_count(mesh) : -1;
  const uint64_t gv = mesh_vertices >= 0 ? static_cast<uint64_t>(mesh_vertices) : kAny;
  bool ok = w_ok;
  const bool weld_ok =
      uints(*surface, sp, "weldMap", kUnsignedInt, gv,
            "the number of glTF vertices of mesh " + std::to_string(mesh) + ", its primitives' POSITION counts", m.weld_map);
  const bool rep_ok =
      uints(*surface, sp, "representatives", kUnsignedInt, w_ok ? static_cast<uint64_t>(W) : kAny, "surface/vertexCount", m.representative);
  const bool rest_ok =
      floats(*surface, sp, "restPositions", "VEC3", w_ok ? static_cast<uint64_t>(W) : kAny, "surface/vertexCount", m.rest_positions);
  std::vector<uint32_t> tris;
  bool tri_ok = uints(*surface, sp, "triangles", kUnsignedInt, kAny, "", tris);
  m.gltf_vertex_count = static_cast<uint32_t>(m.weld_map.size());
  bool weld = w_ok && weld_ok && rep_ok;
  if (weld)
    for (size_t v = 0; v < m.weld_map.size(); ++v)
      if (m.weld_map[v] >= static_cast<uint64_t>(W)) {
        sink.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(sp, "weldMap"),
                 "Element " + std::to_string(v) + " is welded vertex " + std::to_string(m.weld_map[v]) + ", but vertexCount is " +
                     std::to_string(W) + ".");
        weld = false;
        break;
      }
  if (weld)
    for (size_t w = 0; w < m.representative.size(); ++w) {
      const uint32_t r = m.representative[w];
      if (r >= m.weld_map.size() || m.weld_map[r] != w) {
        sink.add("TSK_WELD_INCONSISTENT", pointer_join(sp, "representatives"),
                 "Element " + std::to_string(w) + " is glTF vertex " + std::to_string(r) +
                     (r >= m.weld_map.size()
                          ? ", which does not exist."
                          : ", which weldMap welds to " + std::to_string(m.weld_map[r]) + ", not to " + std::to_string(w) + "."));
        weld = false;
        break;
      }
    }
  out.weld_ok = weld;
  ok = ok && weld && rest_ok && tri_ok;
  if (tri_ok && tris.size() % 3 != 0) {
    sink.add("TSK_ACCESSOR_COUNT_MISMATCH", pointer_join(sp, "triangles"),
             "Count " + std::to_string(tris.size()) + " is not a multiple of 3 (three corners per triangle).");
    ok = tri_ok = false;
  }
  if (tri_ok && w_ok) {
    for (size_t t = 0; t + 2 < tris.size(); t += 3) {
      const Triangle tri{tris[t], tris[t + 1], tris[t + 2]};
      if (std::max({tri[0], tri[1], tri[2]}) >= static_cast<uint64_t>(W)) {
        sink.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(sp, "triangles"),
                 "Triangle " + std::to_string(t / 3) + " names vertex " + std::to_string(std::max({tri[0], tri[1], tri[2]})) +
                     ", but vertexCount is " + std::to_string(W) + ".");
        ok = tri_ok = false;
        break;
      }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
        sink.add("TSK_TRIANGLE_DEGENERATE", pointer_join(sp, "triangles"),
                 "Triangle " + std::to_string(t / 3) + " repeats a corner (" + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) +
                     ", " + std::to_string(tri[2]) + ").");
        ok = tri_ok = false;
        break;
      }
      m.triangles.push_back(tri);
    }
  }
  if (!tri_ok) m.triangles.clear();
  out.surface_ok = ok;
}

// poisson/: the free set, the active set, the areas, the incidence lists; then the factor.
void Reader::poisson(const json& e) {
  const json* poisson = props.object(e, ptr, "poisson", true);
  if (!poisson) return;
  const std::string pp = pointer_join(ptr, "poisson");
  unknown_properties(*poisson, pp,
                     {"freeVertices", "activeTriangles", "areas", "incidenceOffsets", "incidenceTriangles", "incidenceCorners", "factor"});
  const uint64_t W = m.representative.size();
  const bool surface = out.surface_ok;
  const bool free_ok = uints(*poisson, pp, "freeVertices", kUnsignedInt, kAny, "", m.free_vertices) &&
                       (!surface || ascending_below(m.free_vertices, W, pointer_join(pp, "freeVertices"), "welded vertex"));
  const uint64_t N = free_ok ? m.free_vertices.size() : kAny;
  const bool active_ok =
      uints(*poisson, pp, "activeTriangles", kUnsignedInt, kAny, "", m.active_triangles) &&
      (!surface || ascending_below(m.active_triangles, m.triangles.size(), pointer_join(pp, "activeTriangles"), "triangle"));
  const uint64_t A = active_ok ? m.active_triangles.size() : kAny;
  const bool area_ok = floats(*poisson, pp, "areas", "SCALAR", A, "the count of poisson/activeTriangles", m.area);
  bool ok = free_ok && active_ok && area_ok && surface;
  if (area_ok)
    for (size_t k = 0; k < m.area.size(); ++k)
      if (!(m.area[k] > 0.f)) {
        sink.add("TSK_AREA_INVALID", pointer_join(pp, "areas"),
                 "Element " + std::to_string(k) + " is " + std::to_string(m.area[k]) + "; every active triangle's area must be positive.");
        ok = false;
        break;
      }
  // The active set is exactly the triangles with a free corner.
  std::vector<int32_t> free_index;
  if (free_ok && active_ok && surface) {
    free_index.assign(W, -1);
    for (size_t f = 0; f < m.free_vertices.size(); ++f) free_index[m.free_vertices[f]] = static_cast<int32_t>(f);
    size_t k = 0;
    for (size_t t = 0; t < m.triangles.size() && ok; ++t) {
      const Triangle& tri = m.triangles[t];
      const bool has_free = free_index[tri[0]] >= 0 || free_index[tri[1]] >= 0 || free_index[tri[2]] >= 0;
      const bool listed = k < m.active_triangles.size() && m.active_triangles[k] == t;
      if (listed) ++k;
      if (has_free != listed) {
        sink.add(
            "TSK_ACTIVE_SET_MISMATCH", pointer_join(pp, "activeTriangles"),
            "Triangle " + std::to_string(t) + (has_free ? " has a free corner but is not listed." : " is listed but has no free corner."));
        ok = false;
      }
    }
  }
  // Incidence: CSR lists of (active triangle, corner) per free vertex.
  const bool off_ok = uints(*poisson, pp, "incidenceOffsets", kUnsignedInt, N == kAny ? kAny : N + 1,
                            "the count of poisson/freeVertices + 1", m.incidence_offset);
  bool off_valid = off_ok && !m.incidence_offset.empty() && m.incidence_offset[0] == 0;
  if (off_ok && !off_valid) sink.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceOffsets"), "Element 0 must be 0.");
  for (size_t i = 1; off_valid && i < m.incidence_offset.size(); ++i)
    if (m.incidence_offset[i] < m.incidence_offset[i - 1]) {
      sink.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceOffsets"),
               "Element " + std::to_string(i) + " is smaller than element " + std::to_string(i - 1) + "; offsets must not decrease.");
      off_valid = false;
    }
  const uint64_t I = off_valid ? m.incidence_offset.back() : kAny;
  const bool it_ok =
      uints(*poisson, pp, "incidenceTriangles", kUnsignedInt, I, "the last element of poisson/incidenceOffsets", m.incidence_triangle);
  std::vector<uint32_t> corners;
  const bool ic_ok = uints(*poisson, pp, "incidenceCorners", kUnsignedByte, I, "the last element of poisson/incidenceOffsets", corners);
  m.incidence_corner.assign(corners.begin(), corners.end());
  ok = ok && off_valid && it_ok && ic_ok;
  if (ok) {
    size_t expected = 0;
    for (uint32_t t : m.active_triangles)
      for (uint32_t v : m.triangles[t]) expected += free_index[v] >= 0;
    bool good = m.incidence_triangle.size() == expected;
    if (!good)
      sink.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceTriangles"),
               "There are " + std::to_string(m.incidence_triangle.size()) + " incidences; the active triangles have " +
                   std::to_string(expected) + " free corners.");
    for (size_t f = 0; good && f < m.free_vertices.size(); ++f)
      for (uint32_t i = m.incidence_offset[f]; good && i < m.incidence_offset[f + 1]; ++i) {
        const uint32_t t = m.incidence_triangle[i], corner = corners[i];
        if (t >= m.active_triangles.size() || corner > 2 || m.triangles[m.active_triangles[t]][corner] != m.free_vertices[f] ||
            (i > m.incidence_offset[f] && t <= m.incidence_triangle[i - 1])) {
          sink.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceTriangles"),
                   "Entry " + std::to_string(i) + " (active triangle " + std::to_string(t) + ", corner " + std::to_string(corner) +
                       ") is not the next corner of free vertex " + std::to_string(f) + " (welded " + std::to_string(m.free_vertices[f]) +
                       ") in ascending triangle order.");
          good = false;
        }
      }
    ok = good;
  }
  out.poisson_ok = ok;
  if (ok) check_areas_against_rest(m, ptr, sink);
  factor(*poisson, pp, N);
}

// poisson/factor/: P L_ff Pᵀ = L Lᵀ, L lower triangular in compressed columns, diagonal first.
void Reader::factor(const json& poisson, const std::string& pp, uint64_t N) {
  const json* factor = props.object(poisson, pp, "factor", true);
  if (!factor) return;
  const std::string fp = pointer_join(pp, "factor");
  unknown_properties(*factor, fp, {"size", "permutation", "columnPointers", "rowIndices", "values"});
  int64_t size = 0;
  bool fok = props.integer(*factor, fp, "size", true, size, 1, UINT32_MAX);
  if (fok && N != kAny && static_cast<uint64_t>(size) != N) {
    sink.add("TSK_FACTOR_SIZE_MISMATCH", pointer_join(fp, "size"),
             "size is " + std::to_string(size) + " but there are " + std::to_string(N) + " free vertices.");
    fok = false;
  }
  const uint64_t n = N != kAny ? N : fok ? static_cast<uint64_t>(size) : kAny;
  m.factor_n = n == kAny ? 0 : static_cast<uint32_t>(n);
  const bool perm_ok = uints(*factor, fp, "permutation", kUnsignedInt, n, "factor/size", m.factor_perm);
  if (perm_ok) {
    std::vector<char> seen(m.factor_perm.size(), 0);
    for (size_t i = 0; i < m.factor_perm.size(); ++i) {
      const uint32_t p = m.factor_perm[i];
      if (p >= seen.size() || seen[p]) {
        sink.add("TSK_FACTOR_PERMUTATION_INVALID", pointer_join(fp, "permutation"),
                 "Element " + std::to_string(i) + " (" + std::to_string(p) + ") " +
                     (p >= seen.size() ? "is out of range" : "repeats an earlier element") + ": not a permutation of 0.." +
                     std::to_string(seen.size() - 1) + ".");
        fok = false;
        break;
      }
      seen[p] = 1;
    }
  }
  const bool cp_ok = uints(*factor, fp, "columnPointers", kUnsignedInt, n == kAny ? kAny : n + 1, "factor/size + 1", m.factor_col_ptr);
  bool cp_valid = cp_ok && !m.factor_col_ptr.empty() && m.factor_col_ptr[0] == 0;
  if (cp_ok && !cp_valid) sink.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "columnPointers"), "Element 0 must be 0.");
  for (size_t j = 1; cp_valid && j < m.factor_col_ptr.size(); ++j)
    if (m.factor_col_ptr[j] <= m.factor_col_ptr[j - 1]) {
      sink.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "columnPointers"),
               "Element " + std::to_string(j) + " is not greater than element " + std::to_string(j - 1) + ": column " +
                   std::to_string(j - 1) + " would have no diagonal entry.");
      cp_valid = false;
    }
  const uint64_t nnz = cp_valid ? m.factor_col_ptr.back() : kAny;
  const bool ri_ok = uints(*factor, fp, "rowIndices", kUnsignedInt, nnz, "the last element of factor/columnPointers", m.factor_row_index);
  const bool va_ok = floats(*factor, fp, "values", "SCALAR", nnz, "the last element of factor/columnPointers", m.factor_values);
  fok = fok && perm_ok && cp_valid && ri_ok && va_ok && n != kAny;
  if (fok) {
    for (size_t j = 0; j + 1 < m.factor_col_ptr.size() && fok; ++j) {
      const uint32_t b0 = m.factor_col_ptr[j], b1 = m.factor_col_ptr[j + 1];
      if (m.factor_row_index[b0] != j) {
        sink.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "rowIndices"),
                 "Column " + std::to_string(j) + " starts with row " + std::to_string(m.factor_row_index[b0]) +
                     "; it must start with its diagonal (row " + std::to_string(j) + ").");
        fok = false;
      } else if (!(m.factor_values[b0] > 0.f)) {
        sink.add("TSK_FACTOR_PIVOT_NOT_POSITIVE", pointer_join(fp, "values"),
                 "Column " + std::to_string(j) + "'s diagonal is " + std::to_string(m.factor_values[b0]) +
                     "; a Cholesky factor's pivots are positive.");
        fok = false;
      }
      for (uint32_t i = b0 + 1; i < b1 && fok; ++i)
        if (m.factor_row_index[i] <= m.factor_row_index[i - 1] || m.factor_row_index[i] >= n) {
          sink.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "rowIndices"),
                   "Entry " + std::to_string(i) + " of column " + std::to_string(j) + " is row " + std::to_string(m.factor_row_index[i]) +
                       "; rows below the diagonal must ascend and stay below " + std::to_string(n) + ".");
          fok = false;
        }
    }
  }
  out.factor_ok = fok;
}

// torques/ (layout version 2): two to kMaxTorqueChannels channels, each a skin joint of its own with
// its range, unit and blend polynomials (their triangles and delta predictors: channel_data).
bool Reader::torques(const json& e) {
  const json* list = props.array(e, ptr, "torques", true);
  if (!list) return false;
  const std::string tp = pointer_join(ptr, "torques");
  bool ok = true;
  if (list->size() < 2 || list->size() > static_cast<size_t>(kMaxTorqueChannels)) {
    sink.add("TSK_ARRAY_LENGTH_INVALID", tp,
             "torques has " + std::to_string(list->size()) + " channels; layout version 2 holds 2 to " +
                 std::to_string(kMaxTorqueChannels) + " (one channel is layout version 1).");
    return false;
  }
  for (size_t k = 0; k < list->size(); ++k) {
    const std::string cp = pointer_join(tp, k);
    const json& c = (*list)[k];
    if (!c.is_object()) {
      props.mismatch(c, cp, "object");
      ok = false;
      continue;
    }
    unknown_properties(c, cp, {"joint", "min", "max", "unit", "value", "blend", "triangles", "predictors"});
    TorqueChannel ch;
    int64_t joint;
    bool cok = props.index(c, cp, "joint", true, host.node_count(), joint);
    if (cok) {
      ch.node = static_cast<int>(joint);
      if (skin_joints && !contains(*skin_joints, joint)) {
        sink.add("TSK_TORQUE_JOINT_NOT_IN_SKIN", pointer_join(cp, "joint"),
                 "Node " + std::to_string(joint) + " is not a joint of skin " + std::to_string(skin) + ".");
        cok = false;
      }
      for (size_t j = 0; j < m.channels.size(); ++j)
        if (m.channels[j].node == ch.node) {
          sink.add("TSK_CHANNEL_JOINT_DUPLICATE", pointer_join(cp, "joint"),
                   "Node " + std::to_string(joint) + " is already the joint of torques/" + std::to_string(j) +
                       "; each joint carries one channel.");
          cok = false;
        }
    }
    const bool lo = props.number(c, cp, "min", true, ch.min), hi = props.number(c, cp, "max", true, ch.max);
    if (lo && hi && !(ch.min < ch.max)) {
      sink.add("TSK_TORQUE_RANGE_EMPTY", cp,
               "min (" + std::to_string(ch.min) + ") must be smaller than max (" + std::to_string(ch.max) + ").");
      cok = false;
    }
    if (c.contains("unit") && !props.string(c, cp, "unit", false, ch.unit)) cok = false;
    if (!current_torque(c, cp, lo && hi, ch.min, ch.max, ch.value)) cok = false;
    if (!blend_into(c, cp, ch.rotation_blend, ch.scale_blend)) cok = false;
    ok = ok && cok && lo && hi;
    m.channels.push_back(std::move(ch));
  }
  if (!m.channels.empty()) {  // the one-channel fields mirror channel 0
    m.torque_node = m.channels[0].node;
    m.torque_min = m.channels[0].min;
    m.torque_max = m.channels[0].max;
    m.torque_unit = m.channels[0].unit;
    m.torque_value = m.channels[0].value;
  }
  return ok;
}

// Each channel's triangles (strictly ascending positions in poisson/activeTriangles) and its delta
// predictors (9 × featureCount per listed triangle).
bool Reader::channel_data(const json& e, uint64_t A, int64_t F) {
  const json* list = props.array(e, ptr, "torques", false);
  if (!list || list->size() != m.channels.size()) return false;
  bool ok = true;
  for (size_t k = 0; k < list->size(); ++k) {
    const std::string cp = pointer_join(pointer_join(ptr, "torques"), k);
    TorqueChannel& ch = m.channels[k];
    const bool t_ok = uints((*list)[k], cp, "triangles", kUnsignedInt, kAny, "positions in poisson/activeTriangles", ch.triangles) &&
                      A != kAny && ascending_below(ch.triangles, A, pointer_join(cp, "triangles"), "position in poisson/activeTriangles");
    if (t_ok && ch.triangles.empty()) {
      sink.add("EMPTY_ENTITY", pointer_join(cp, "triangles"), "Entity cannot be empty.");
      ok = false;
    }
    const uint64_t per = t_ok && F > 0 ? 9 * static_cast<uint64_t>(F) * ch.triangles.size() : kAny;
    const bool p_ok = floats((*list)[k], cp, "predictors", "SCALAR", per, "9 x featureCount x #triangles", ch.predictor_delta);
    ok = ok && t_ok && p_ok;
  }
  return ok;
}

// predictors/: the feature count, the rest frames, the predictor ranges; the paper formulation's frames.
void Reader::predictors(const json& e) {
  const json* pred = props.object(e, ptr, "predictors", true);
  if (!pred) return;
  const std::string pp = pointer_join(ptr, "predictors");
  if (layout == TorqueModel::kVersion)
    unknown_properties(*pred, pp, {"featureCount", "restFrameInverses", "min", "max", "frames"});
  else
    unknown_properties(*pred, pp, {"featureCount", "restFrameInverses", "min"});
  const uint64_t A = out.poisson_ok || !m.active_triangles.empty() ? m.active_triangles.size() : kAny;
  int64_t F = 0;
  constexpr int64_t terms = TorqueModel::kTermsPerJoint;
  bool ok = props.integer(*pred, pp, "featureCount", true, F, terms + 1, terms * static_cast<int64_t>(host.node_count()) + 1);
  if (ok && joints >= 0 && F != terms * joints + 1) {
    sink.add("TSK_FEATURE_COUNT_MISMATCH", pointer_join(pp, "featureCount"),
             "featureCount is " + std::to_string(F) + "; with " + std::to_string(joints) + " feature joints it must be 9 x " +
                 std::to_string(joints) + " + 1 = " + std::to_string(terms * joints + 1) + ".");
    ok = false;
  }
  const int64_t f_used = joints >= 0 ? terms * joints + 1 : F;
  const uint64_t per = f_used > 0 && A != kAny ? 9 * static_cast<uint64_t>(f_used) * A : kAny;
  const bool rf_ok = floats(*pred, pp, "restFrameInverses", "MAT3", A, "the count of poisson/activeTriangles", m.rest_frame_inverse);
  const bool mn_ok = floats(*pred, pp, "min", "SCALAR", per, "9 x featureCount x #activeTriangles", m.predictor_min);
  const bool several = layout == TorqueModel::kChannelsVersion;
  const bool mx_ok = several ? channel_data(e, A, f_used)
                             : floats(*pred, pp, "max", "SCALAR", per, "9 x featureCount x #activeTriangles", m.predictor_max);
  ok = ok && rf_ok && mn_ok && mx_ok && A != kAny && joints >= 0;
  if (!frames(*pred, pp, A)) ok = false;
  out.predictors_ok = ok;
  if (ok && out.surface_ok && out.poisson_ok) check_frames_against_rest(m, ptr, sink);
}

bool Reader::frames(const json& pred, const std::string& pp, uint64_t A) {
  const json* frames = props.object(pred, pp, "frames", m.formulation == Formulation::Paper);
  if (m.formulation != Formulation::Paper) {
    if (frames)
      sink.add("TSK_FRAMES_IGNORED", pointer_join(pp, "frames"),
               std::string("predictors.frames is only read by the \"paper\" formulation; this model is ") +
                   formulation_name(m.formulation) + ".");
    return true;
  }
  if (!frames) return false;
  const std::string fp = pointer_join(pp, "frames");
  unknown_properties(*frames, fp, {"nodes", "triangleFrames"});
  const json* nodes = props.array(*frames, fp, "nodes", true);
  bool nodes_ok = nodes != nullptr;
  if (nodes && nodes->empty()) {
    sink.add("EMPTY_ENTITY", pointer_join(fp, "nodes"), "Entity cannot be empty.");
    nodes_ok = false;
  }
  for (size_t i = 0; nodes && i < nodes->size(); ++i) {
    int64_t v;
    const std::string p = pointer_join(pointer_join(fp, "nodes"), i);
    if (!props.as_integer((*nodes)[i], p, v)) {
      nodes_ok = false;
    } else if (v < -1 || v >= static_cast<int64_t>(host.node_count())) {
      sink.add(v < -1 ? "VALUE_NOT_IN_RANGE" : "UNRESOLVED_REFERENCE", p,
               (v < -1 ? "Value " : "Unresolved reference: ") + std::to_string(v) + " (a node index, or -1 for the identity frame).");
      nodes_ok = false;
    } else if (contains_int(m.frame_nodes, static_cast<int>(v))) {
      sink.add("DUPLICATE_ELEMENTS", p, "Duplicate element: frame node " + std::to_string(v) + ".");
      nodes_ok = false;
    } else {
      m.frame_nodes.push_back(static_cast<int>(v));
    }
  }
  std::vector<uint32_t> tf;
  const bool tf_ok = uints(*frames, fp, "triangleFrames", kUnsignedShort, A, "the count of poisson/activeTriangles", tf);
  bool ok = tf_ok && nodes_ok;
  if (ok)
    for (size_t k = 0; k < tf.size(); ++k)
      if (tf[k] >= m.frame_nodes.size()) {
        sink.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(fp, "triangleFrames"),
                 "Element " + std::to_string(k) + " is frame " + std::to_string(tf[k]) + ", but frames.nodes has " +
                     std::to_string(m.frame_nodes.size()) + ".");
        ok = false;
        break;
      }
  for (uint32_t f : tf) m.triangle_frame.push_back(static_cast<uint16_t>(f));
  return ok;
}

Vec3 rest_vertex(const TorqueModel& m, uint32_t v) {
  return Vec3(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
}

}  // namespace

void check_areas_against_rest(const TorqueModel& m, const std::string& pointer, IssueSink& sink) {
  size_t bad = 0, first = 0;
  double first_stored = 0, first_rest = 0;
  for (size_t k = 0; k < m.active_triangles.size(); ++k) {
    const Triangle& t = m.triangles[m.active_triangles[k]];
    const double a = 0.5 * (rest_vertex(m, t[1]) - rest_vertex(m, t[0])).cross(rest_vertex(m, t[2]) - rest_vertex(m, t[0])).norm();
    if (std::abs(m.area[k] - a) > kAreaTolerance * a && bad++ == 0) {
      first = k;
      first_stored = m.area[k];
      first_rest = a;
    }
  }
  if (bad)
    sink.add("TSK_AREA_MISMATCH", pointer_join(pointer_join(pointer, "poisson"), "areas"),
             "Element " + std::to_string(first) + " is " + std::to_string(first_stored) + " but the rest triangle's area is " +
                 std::to_string(first_rest) + " (" + std::to_string(bad) + " of " + std::to_string(m.active_triangles.size()) +
                 " differ by more than 1e-5 relative).");
}

void check_frames_against_rest(const TorqueModel& m, const std::string& pointer, IssueSink& sink) {
  size_t bad = 0, first = 0;
  double first_ratio = 0;
  for (size_t k = 0; k < m.active_triangles.size(); ++k) {
    const Triangle& t = m.triangles[m.active_triangles[k]];
    const Mat3 V = triangle_frame(rest_vertex(m, t[0]), rest_vertex(m, t[1]), rest_vertex(m, t[2]));
    Mat3 S;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) S(r, c) = m.rest_frame_inverse[9 * k + 3 * c + r];
    const double residual = (V * S - Mat3::Identity()).cwiseAbs().maxCoeff();
    const double scale = (V.cwiseAbs() * S.cwiseAbs()).maxCoeff();
    const double ratio = residual / std::max(scale, 1e-300);
    if (!(ratio <= kFrameTolerance) && bad++ == 0) {
      first = k;
      first_ratio = ratio;
    }
  }
  if (bad)
    sink.add("TSK_REST_FRAME_MISMATCH", pointer_join(pointer_join(pointer, "predictors"), "restFrameInverses"),
             "Matrix " + std::to_string(first) + " is not the inverse of its rest triangle's frame (|V*Vinv - I| is " +
                 std::to_string(first_ratio) + " of |V|*|Vinv|; tolerance 1e-5); " + std::to_string(bad) + " of " +
                 std::to_string(m.active_triangles.size()) + " matrices differ.");
}

ExtensionRead read_extension(const nlohmann::json& e, const std::string& pointer, int64_t node, const ExtensionHost& host,
                             IssueSink& sink) {
  ExtensionRead out;
  Reader r{host, sink, Props(sink), pointer, out, out.model};
  out.model.mesh_node = static_cast<int>(node);
  if (!e.is_object()) {
    r.props.mismatch(e, pointer, "object");
    return out;
  }
  if (!r.version(e)) return out;  // nothing else can be read
  const bool header = r.header(e, node);
  const bool several = r.layout == TorqueModel::kChannelsVersion;
  const bool torque = several ? r.torques(e) : r.torque(e);
  const bool features = r.features(e);
  const bool blend = several || r.blend(e);
  out.header_ok = header && torque && features && blend;
  r.surface(e, node);
  r.poisson(e);
  r.predictors(e);
  return out;
}

}  // namespace tsk
