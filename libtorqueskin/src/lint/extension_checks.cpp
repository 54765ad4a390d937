#include "lint/extension_checks.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <set>

namespace tsk::lint {

namespace {

constexpr const char* kName = "TSK_torque_skinning";
constexpr uint64_t kAny = UINT64_MAX;  // count not derivable (its source is broken: reported there)
// |q| − 1 of a float32 rest rotation (the reader's tolerance).
constexpr double kUnitQuaternionTolerance = 1e-5;
// glTF vertices welded together lie within 1e-6 × the bounding-box diagonal (mesh/weld.h, spec V6);
// the small margin covers the rounding of the diagonal itself.
constexpr double kWeldTolerance = 1e-6 * (1.0 + 1e-6);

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

void unknown_properties(const json& obj, const std::string& ptr, std::initializer_list<const char*> known, Collector& report) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = it.key() == "extensions" || it.key() == "extras";
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok)
      report.add("TSK_UNKNOWN_PROPERTY", pointer_join(ptr, it.key()), "Property '" + it.key() + "' is not part of TSK_torque_skinning layout version 1; readers ignore it.");
  }
}

// The extension's accessor properties: the index resolves, the format is the layout's, the count is
// the one the rest of the data implies; then the data is read.
class AccessorProps {
 public:
  AccessorProps(const GltfData& data, Props props) : data_(data), props_(props), report_(props.report()) {}

  bool resolve(const json& obj, const std::string& ptr, const char* key, int ct, const char* type, uint64_t expected, const std::string& why,
               int64_t& index) const {
    if (!props_.index(obj, ptr, key, true, data_.accessor_count(), index)) return false;
    const std::string p = pointer_join(ptr, key);
    const AccessorDesc& a = *data_.accessor(index);
    if (!a.components || !a.component_type) {
      report_.add("TSK_ACCESSOR_INVALID_FORMAT", p, "Accessor " + std::to_string(index) + " is invalid (see /accessors/" + std::to_string(index) + "); the layout requires " + ct_name(ct) + " " + type + ".");
      return false;
    }
    if (a.component_type != ct || a.type != type || a.normalized || a.sparse) {
      report_.add("TSK_ACCESSOR_INVALID_FORMAT", p,
                  "Accessor " + std::to_string(index) + " is " + (a.normalized ? "normalized " : "") + (a.sparse ? "sparse " : "") + ct_name(a.component_type) + " " + a.type +
                      "; the layout requires " + ct_name(ct) + " " + type + ", neither normalized nor sparse.");
      return false;
    }
    if (a.view_has_stride || a.view_has_target)
      report_.add("TSK_ACCESSOR_INVALID_FORMAT", p,
                  "Accessor " + std::to_string(index) + "'s bufferView has " + (a.view_has_stride ? "byteStride" : "target") + "; the extension's data is tightly packed non-vertex data (neither byteStride nor target).");
    if (expected != kAny && a.count != expected) {
      report_.add("TSK_ACCESSOR_COUNT_MISMATCH", p,
                  "Accessor " + std::to_string(index) + " has count " + std::to_string(a.count) + "; expected " + std::to_string(expected) + " (" + why + ").");
      return false;
    }
    return a.usable;
  }
  bool uints(const json& obj, const std::string& ptr, const char* key, int ct, uint64_t expected, const std::string& why, std::vector<uint32_t>& out) const {
    int64_t index;
    return resolve(obj, ptr, key, ct, "SCALAR", expected, why, index) && data_.read_uints(index, out);
  }
  bool floats(const json& obj, const std::string& ptr, const char* key, const char* type, uint64_t expected, const std::string& why,
              std::vector<float>& out) const {
    int64_t index;
    std::vector<double> d;
    if (!resolve(obj, ptr, key, kFloat, type, expected, why, index) || !data_.read_doubles(index, d)) return false;
    out.assign(d.begin(), d.end());
    for (float f : out)
      if (!std::isfinite(f)) return false;  // ACCESSOR_INVALID_FLOAT, reported on the accessor
    return true;
  }

 private:
  const GltfData& data_;
  Props props_;
  Collector& report_;
};

bool contains(const std::vector<int64_t>& v, int64_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }
bool contains_int(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// A strictly ascending list of values below `limit`; reports the first offender.
bool ascending_below(const std::vector<uint32_t>& v, uint64_t limit, const std::string& ptr, const std::string& what, Collector& report) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] >= limit) {
      report.add("TSK_INDEX_OUT_OF_RANGE", ptr, "Element " + std::to_string(i) + " is " + std::to_string(v[i]) + ", not a " + what + " (< " + std::to_string(limit) + ").");
      return false;
    }
    if (i && v[i] <= v[i - 1]) {
      report.add("TSK_NOT_ASCENDING", ptr, "Element " + std::to_string(i) + " (" + std::to_string(v[i]) + ") is not greater than element " + std::to_string(i - 1) + " (" + std::to_string(v[i - 1]) + "); the list must be strictly ascending.");
      return false;
    }
  }
  return true;
}

struct Context {
  const json& doc;
  const GltfData& data;
  const CoreFacts& facts;
  Collector& report;
  Props props;
  AccessorProps acc;
};

void check_surface(Context& c, const json& e, const std::string& ptr, const MeshFacts* mesh, const json* node_weights, int64_t mesh_index,
                   ExtensionFinding& out) {
  TorqueModel& m = out.model;
  const json* surface = c.props.object(e, ptr, "surface", true);
  if (!surface) return;
  const std::string sp = pointer_join(ptr, "surface");
  unknown_properties(*surface, sp, {"vertexCount", "weldMap", "representatives", "restPositions", "triangles"}, c.report);
  int64_t W = 0;
  const bool w_ok = c.props.integer(*surface, sp, "vertexCount", true, W, 3, UINT32_MAX);
  const uint64_t gv = mesh && mesh->vertex_count >= 0 ? static_cast<uint64_t>(mesh->vertex_count) : kAny;
  bool ok = w_ok;
  const bool weld_ok = c.acc.uints(*surface, sp, "weldMap", kUnsignedInt, gv, "the number of glTF vertices of mesh " + std::to_string(mesh_index) + ", its primitives' POSITION counts", m.weld_map);
  const bool rep_ok = c.acc.uints(*surface, sp, "representatives", kUnsignedInt, w_ok ? static_cast<uint64_t>(W) : kAny, "surface/vertexCount", m.representative);
  const bool rest_ok = c.acc.floats(*surface, sp, "restPositions", "VEC3", w_ok ? static_cast<uint64_t>(W) : kAny, "surface/vertexCount", m.rest_positions);
  std::vector<uint32_t> tris;
  bool tri_ok = c.acc.uints(*surface, sp, "triangles", kUnsignedInt, kAny, "", tris);
  ok = ok && weld_ok && rep_ok && rest_ok && tri_ok;
  m.gltf_vertex_count = static_cast<uint32_t>(m.weld_map.size());
  if (weld_ok && w_ok)
    for (size_t v = 0; v < m.weld_map.size(); ++v)
      if (m.weld_map[v] >= static_cast<uint64_t>(W)) {
        c.report.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(sp, "weldMap"), "Element " + std::to_string(v) + " is welded vertex " + std::to_string(m.weld_map[v]) + ", but vertexCount is " + std::to_string(W) + ".");
        ok = false;
        break;
      }
  if (ok) {
    for (size_t w = 0; w < m.representative.size(); ++w) {
      const uint32_t r = m.representative[w];
      if (r >= m.weld_map.size() || m.weld_map[r] != w) {
        c.report.add("TSK_WELD_INCONSISTENT", pointer_join(sp, "representatives"),
                     "Element " + std::to_string(w) + " is glTF vertex " + std::to_string(r) + (r >= m.weld_map.size() ? ", which does not exist." : ", which weldMap welds to " + std::to_string(m.weld_map[r]) + ", not to " + std::to_string(w) + "."));
        ok = false;
        break;
      }
    }
  }
  if (ok) {
    // glTF vertices welded together share a position (the mesh unchanged since the fit).
    std::vector<double> bind;
    if (mesh_bind_positions(c.doc, c.data, c.facts, mesh_index, node_weights, bind) && bind.size() == 3 * m.weld_map.size()) {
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
          c.report.add("TSK_WELD_POSITION_MISMATCH", pointer_join(sp, "weldMap"),
                       "glTF vertex " + std::to_string(v) + " is welded to vertex " + std::to_string(m.weld_map[v]) + " but lies " + std::to_string(std::sqrt(d2)) +
                           " from its representative (glTF vertex " + std::to_string(r) + "); the mesh was edited after fitting.");
          break;
        }
      }
    }
  }
  if (tri_ok) {
    if (tris.size() % 3 != 0) {
      c.report.add("TSK_ACCESSOR_COUNT_MISMATCH", pointer_join(sp, "triangles"), "Count " + std::to_string(tris.size()) + " is not a multiple of 3 (three corners per triangle).");
      ok = tri_ok = false;
    }
  }
  if (tri_ok && w_ok) {
    for (size_t t = 0; t + 2 < tris.size(); t += 3) {
      const Triangle tri{tris[t], tris[t + 1], tris[t + 2]};
      if (std::max({tri[0], tri[1], tri[2]}) >= static_cast<uint64_t>(W)) {
        c.report.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(sp, "triangles"), "Triangle " + std::to_string(t / 3) + " names vertex " + std::to_string(std::max({tri[0], tri[1], tri[2]})) + ", but vertexCount is " + std::to_string(W) + ".");
        ok = tri_ok = false;
        break;
      }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
        c.report.add("TSK_TRIANGLE_DEGENERATE", pointer_join(sp, "triangles"), "Triangle " + std::to_string(t / 3) + " repeats a corner (" + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ").");
        ok = tri_ok = false;
        break;
      }
      m.triangles.push_back(tri);
    }
  }
  if (!tri_ok) m.triangles.clear();
  out.surface_ok = ok;
}

void check_poisson(Context& c, const json& e, const std::string& ptr, ExtensionFinding& out) {
  TorqueModel& m = out.model;
  const json* poisson = c.props.object(e, ptr, "poisson", true);
  if (!poisson) return;
  const std::string pp = pointer_join(ptr, "poisson");
  unknown_properties(*poisson, pp, {"freeVertices", "activeTriangles", "areas", "incidenceOffsets", "incidenceTriangles", "incidenceCorners", "factor"}, c.report);
  const uint64_t W = m.representative.size();
  const bool surface = out.surface_ok;
  bool ok = true;
  const bool free_ok = c.acc.uints(*poisson, pp, "freeVertices", kUnsignedInt, kAny, "", m.free_vertices) &&
                       (!surface || ascending_below(m.free_vertices, W, pointer_join(pp, "freeVertices"), "welded vertex", c.report));
  const uint64_t N = free_ok ? m.free_vertices.size() : kAny;
  const bool active_ok = c.acc.uints(*poisson, pp, "activeTriangles", kUnsignedInt, kAny, "", m.active_triangles) &&
                         (!surface || ascending_below(m.active_triangles, m.triangles.size(), pointer_join(pp, "activeTriangles"), "triangle", c.report));
  const uint64_t A = active_ok ? m.active_triangles.size() : kAny;
  const bool area_ok = c.acc.floats(*poisson, pp, "areas", "SCALAR", A, "the count of poisson/activeTriangles", m.area);
  ok = free_ok && active_ok && area_ok && surface;
  if (area_ok)
    for (size_t k = 0; k < m.area.size(); ++k)
      if (!(m.area[k] > 0.f)) {
        c.report.add("TSK_AREA_INVALID", pointer_join(pp, "areas"), "Element " + std::to_string(k) + " is " + std::to_string(m.area[k]) + "; every active triangle's area must be positive.");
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
        c.report.add("TSK_ACTIVE_SET_MISMATCH", pointer_join(pp, "activeTriangles"),
                     "Triangle " + std::to_string(t) + (has_free ? " has a free corner but is not listed." : " is listed but has no free corner."));
        ok = false;
      }
    }
  }
  // Incidence: CSR lists of (active triangle, corner) per free vertex.
  const bool off_ok = c.acc.uints(*poisson, pp, "incidenceOffsets", kUnsignedInt, N == kAny ? kAny : N + 1, "the count of poisson/freeVertices + 1", m.incidence_offset);
  bool off_valid = off_ok && !m.incidence_offset.empty() && m.incidence_offset[0] == 0;
  if (off_ok && !off_valid) c.report.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceOffsets"), "Element 0 must be 0.");
  for (size_t i = 1; off_valid && i < m.incidence_offset.size(); ++i)
    if (m.incidence_offset[i] < m.incidence_offset[i - 1]) {
      c.report.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceOffsets"), "Element " + std::to_string(i) + " is smaller than element " + std::to_string(i - 1) + "; offsets must not decrease.");
      off_valid = false;
    }
  const uint64_t I = off_valid ? m.incidence_offset.back() : kAny;
  const bool it_ok = c.acc.uints(*poisson, pp, "incidenceTriangles", kUnsignedInt, I, "the last element of poisson/incidenceOffsets", m.incidence_triangle);
  std::vector<uint32_t> corners;
  const bool ic_ok = c.acc.uints(*poisson, pp, "incidenceCorners", kUnsignedByte, I, "the last element of poisson/incidenceOffsets", corners);
  m.incidence_corner.assign(corners.begin(), corners.end());
  ok = ok && off_valid && it_ok && ic_ok;
  if (ok) {
    size_t expected = 0;
    for (uint32_t t : m.active_triangles)
      for (uint32_t v : m.triangles[t]) expected += free_index[v] >= 0;
    bool good = m.incidence_triangle.size() == expected;
    if (!good)
      c.report.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceTriangles"),
                   "There are " + std::to_string(m.incidence_triangle.size()) + " incidences; the active triangles have " + std::to_string(expected) + " free corners.");
    for (size_t f = 0; good && f < m.free_vertices.size(); ++f)
      for (uint32_t i = m.incidence_offset[f]; good && i < m.incidence_offset[f + 1]; ++i) {
        const uint32_t t = m.incidence_triangle[i], corner = corners[i];
        if (t >= m.active_triangles.size() || corner > 2 || m.triangles[m.active_triangles[t]][corner] != m.free_vertices[f] ||
            (i > m.incidence_offset[f] && t <= m.incidence_triangle[i - 1])) {
          c.report.add("TSK_INCIDENCE_INVALID", pointer_join(pp, "incidenceTriangles"),
                       "Entry " + std::to_string(i) + " (active triangle " + std::to_string(t) + ", corner " + std::to_string(corner) + ") is not the next corner of free vertex " +
                           std::to_string(f) + " (welded " + std::to_string(m.free_vertices[f]) + ") in ascending triangle order.");
          good = false;
        }
      }
    ok = good;
  }
  out.poisson_ok = ok;

  // The factor: P L_ff Pᵀ = L Lᵀ, L lower triangular in compressed columns, diagonal first.
  const json* factor = c.props.object(*poisson, pp, "factor", true);
  if (!factor) return;
  const std::string fp = pointer_join(pp, "factor");
  unknown_properties(*factor, fp, {"size", "permutation", "columnPointers", "rowIndices", "values"}, c.report);
  int64_t size = 0;
  bool fok = c.props.integer(*factor, fp, "size", true, size, 1, UINT32_MAX);
  if (fok && N != kAny && static_cast<uint64_t>(size) != N) {
    c.report.add("TSK_FACTOR_SIZE_MISMATCH", pointer_join(fp, "size"), "size is " + std::to_string(size) + " but there are " + std::to_string(N) + " free vertices.");
    fok = false;
  }
  const uint64_t n = N != kAny ? N : fok ? static_cast<uint64_t>(size) : kAny;
  m.factor_n = n == kAny ? 0 : static_cast<uint32_t>(n);
  const bool perm_ok = c.acc.uints(*factor, fp, "permutation", kUnsignedInt, n, "factor/size", m.factor_perm);
  if (perm_ok) {
    std::vector<char> seen(m.factor_perm.size(), 0);
    for (size_t i = 0; i < m.factor_perm.size(); ++i) {
      const uint32_t p = m.factor_perm[i];
      if (p >= seen.size() || seen[p]) {
        c.report.add("TSK_FACTOR_PERMUTATION_INVALID", pointer_join(fp, "permutation"),
                     "Element " + std::to_string(i) + " (" + std::to_string(p) + ") " + (p >= seen.size() ? "is out of range" : "repeats an earlier element") + ": not a permutation of 0.." + std::to_string(seen.size() - 1) + ".");
        fok = false;
        break;
      }
      seen[p] = 1;
    }
  }
  const bool cp_ok = c.acc.uints(*factor, fp, "columnPointers", kUnsignedInt, n == kAny ? kAny : n + 1, "factor/size + 1", m.factor_col_ptr);
  bool cp_valid = cp_ok && !m.factor_col_ptr.empty() && m.factor_col_ptr[0] == 0;
  if (cp_ok && !cp_valid) c.report.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "columnPointers"), "Element 0 must be 0.");
  for (size_t j = 1; cp_valid && j < m.factor_col_ptr.size(); ++j)
    if (m.factor_col_ptr[j] <= m.factor_col_ptr[j - 1]) {
      c.report.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "columnPointers"),
                   "Element " + std::to_string(j) + " is not greater than element " + std::to_string(j - 1) + ": column " + std::to_string(j - 1) + " would have no diagonal entry.");
      cp_valid = false;
    }
  const uint64_t nnz = cp_valid ? m.factor_col_ptr.back() : kAny;
  const bool ri_ok = c.acc.uints(*factor, fp, "rowIndices", kUnsignedInt, nnz, "the last element of factor/columnPointers", m.factor_row_index);
  const bool va_ok = c.acc.floats(*factor, fp, "values", "SCALAR", nnz, "the last element of factor/columnPointers", m.factor_values);
  fok = fok && perm_ok && cp_valid && ri_ok && va_ok && n != kAny;
  if (fok) {
    for (size_t j = 0; j + 1 < m.factor_col_ptr.size() && fok; ++j) {
      const uint32_t b0 = m.factor_col_ptr[j], b1 = m.factor_col_ptr[j + 1];
      if (m.factor_row_index[b0] != j) {
        c.report.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "rowIndices"),
                     "Column " + std::to_string(j) + " starts with row " + std::to_string(m.factor_row_index[b0]) + "; it must start with its diagonal (row " + std::to_string(j) + ").");
        fok = false;
      } else if (!(m.factor_values[b0] > 0.f)) {
        c.report.add("TSK_FACTOR_PIVOT_NOT_POSITIVE", pointer_join(fp, "values"), "Column " + std::to_string(j) + "'s diagonal is " + std::to_string(m.factor_values[b0]) + "; a Cholesky factor's pivots are positive.");
        fok = false;
      }
      for (uint32_t i = b0 + 1; i < b1 && fok; ++i)
        if (m.factor_row_index[i] <= m.factor_row_index[i - 1] || m.factor_row_index[i] >= n) {
          c.report.add("TSK_FACTOR_STRUCTURE_INVALID", pointer_join(fp, "rowIndices"),
                       "Entry " + std::to_string(i) + " of column " + std::to_string(j) + " is row " + std::to_string(m.factor_row_index[i]) + "; rows below the diagonal must ascend and stay below " + std::to_string(n) + ".");
          fok = false;
        }
    }
  }
  out.factor_ok = fok;
}

void check_predictors(Context& c, const json& e, const std::string& ptr, int64_t joints, ExtensionFinding& out) {
  TorqueModel& m = out.model;
  const json* pred = c.props.object(e, ptr, "predictors", true);
  if (!pred) return;
  const std::string pp = pointer_join(ptr, "predictors");
  unknown_properties(*pred, pp, {"featureCount", "restFrameInverses", "min", "max", "frames"}, c.report);
  const uint64_t A = out.poisson_ok || !m.active_triangles.empty() ? m.active_triangles.size() : kAny;
  int64_t F = 0;
  constexpr int64_t terms = TorqueModel::kTermsPerJoint;
  bool ok = c.props.integer(*pred, pp, "featureCount", true, F, terms + 1, terms * static_cast<int64_t>(c.facts.node_count) + 1);
  if (ok && joints >= 0 && F != terms * joints + 1) {
    c.report.add("TSK_FEATURE_COUNT_MISMATCH", pointer_join(pp, "featureCount"),
                 "featureCount is " + std::to_string(F) + "; with " + std::to_string(joints) + " feature joints it must be 9 x " + std::to_string(joints) + " + 1 = " + std::to_string(terms * joints + 1) + ".");
    ok = false;
  }
  const int64_t f_used = joints >= 0 ? terms * joints + 1 : F;
  const uint64_t per = f_used > 0 && A != kAny ? 9 * static_cast<uint64_t>(f_used) * A : kAny;
  const bool rf_ok = c.acc.floats(*pred, pp, "restFrameInverses", "MAT3", A, "the count of poisson/activeTriangles", m.rest_frame_inverse);
  const bool mn_ok = c.acc.floats(*pred, pp, "min", "SCALAR", per, "9 x featureCount x #activeTriangles", m.predictor_min);
  const bool mx_ok = c.acc.floats(*pred, pp, "max", "SCALAR", per, "9 x featureCount x #activeTriangles", m.predictor_max);
  ok = ok && rf_ok && mn_ok && mx_ok && A != kAny && joints >= 0;
  const json* frames = c.props.object(*pred, pp, "frames", m.formulation == Formulation::Paper);
  if (frames && m.formulation != Formulation::Paper)
    c.report.add("TSK_FRAMES_IGNORED", pointer_join(pp, "frames"), "predictors.frames is only read by the \"paper\" formulation; this model is lbs-relative.");
  if (frames && m.formulation == Formulation::Paper) {
    const std::string fp = pointer_join(pp, "frames");
    unknown_properties(*frames, fp, {"nodes", "triangleFrames"}, c.report);
    const json* nodes = c.props.array(*frames, fp, "nodes", true);
    bool nodes_ok = nodes != nullptr;
    if (nodes && nodes->empty()) {
      c.report.add("EMPTY_ENTITY", pointer_join(fp, "nodes"), "Entity cannot be empty.");
      nodes_ok = false;
    }
    for (size_t i = 0; nodes && i < nodes->size(); ++i) {
      int64_t v;
      const std::string p = pointer_join(pointer_join(fp, "nodes"), i);
      if (!c.props.as_integer((*nodes)[i], p, v)) {
        nodes_ok = false;
      } else if (v < -1 || v >= static_cast<int64_t>(c.facts.node_count)) {
        c.report.add(v < -1 ? "VALUE_NOT_IN_RANGE" : "UNRESOLVED_REFERENCE", p, (v < -1 ? "Value " : "Unresolved reference: ") + std::to_string(v) + " (a node index, or -1 for the identity frame).");
        nodes_ok = false;
      } else if (contains_int(m.frame_nodes, static_cast<int>(v))) {
        c.report.add("DUPLICATE_ELEMENTS", p, "Duplicate element: frame node " + std::to_string(v) + ".");
        nodes_ok = false;
      } else {
        m.frame_nodes.push_back(static_cast<int>(v));
      }
    }
    std::vector<uint32_t> tf;
    const bool tf_ok = c.acc.uints(*frames, fp, "triangleFrames", kUnsignedShort, A, "the count of poisson/activeTriangles", tf);
    if (tf_ok && nodes_ok)
      for (size_t k = 0; k < tf.size(); ++k)
        if (tf[k] >= m.frame_nodes.size()) {
          c.report.add("TSK_INDEX_OUT_OF_RANGE", pointer_join(fp, "triangleFrames"), "Element " + std::to_string(k) + " is frame " + std::to_string(tf[k]) + ", but frames.nodes has " + std::to_string(m.frame_nodes.size()) + ".");
          ok = false;
          break;
        }
    for (uint32_t f : tf) m.triangle_frame.push_back(static_cast<uint16_t>(f));
    ok = ok && tf_ok && nodes_ok;
  } else if (m.formulation == Formulation::Paper) {
    ok = false;
  }
  out.predictors_ok = ok;
}

void check_one(Context& c, int64_t node, ExtensionFinding& out) {
  const json& e = c.doc["nodes"][static_cast<size_t>(node)]["extensions"][kName];
  const std::string& ptr = out.pointer;
  TorqueModel& m = out.model;
  m.mesh_node = static_cast<int>(node);
  if (!e.is_object()) {
    c.props.mismatch(e, ptr, "object");
    return;
  }
  unknown_properties(e, ptr, {"version", "formulation", "skin", "torque", "features", "blend", "surface", "poisson", "predictors"}, c.report);
  int64_t version = 0;
  if (!c.props.integer(e, ptr, "version", true, version, std::numeric_limits<int64_t>::min())) return;
  if (version != TorqueModel::kVersion) {
    c.report.add("TSK_VERSION_UNSUPPORTED", pointer_join(ptr, "version"), "Layout version " + std::to_string(version) + " is not supported (this torqueskin reads version " + std::to_string(TorqueModel::kVersion) + "); nothing else was checked.");
    return;
  }
  std::string formulation;
  if (c.props.string(e, ptr, "formulation", true, formulation)) {
    if (formulation == "paper") m.formulation = Formulation::Paper;
    else if (formulation != "lbs-relative")
      c.report.add("TSK_FORMULATION_UNSUPPORTED", pointer_join(ptr, "formulation"), "formulation is \"" + formulation + "\"; it must be \"lbs-relative\" or \"paper\".");
  }
  // Placement: the skinned mesh node, and its skin.
  const int64_t node_mesh = c.facts.node_mesh[static_cast<size_t>(node)], node_skin = c.facts.node_skin[static_cast<size_t>(node)];
  const json& node_json = c.doc["nodes"][static_cast<size_t>(node)];
  const MeshFacts* mesh = node_mesh >= 0 ? &c.facts.meshes[static_cast<size_t>(node_mesh)] : nullptr;
  if ((node_mesh < 0 && !node_json.contains("mesh")) || (node_skin < 0 && !node_json.contains("skin")))
    c.report.add("TSK_NOT_ON_SKINNED_MESH", ptr, std::string("The extension's node has no ") + (node_mesh < 0 && !node_json.contains("mesh") ? "mesh" : "skin") + "; it belongs on the skinned mesh node it was fitted for.");
  if (mesh && mesh->ok && !mesh->triangles_only)
    c.report.add("TSK_MESH_NOT_TRIANGLES", pointer_join(pointer_join("/meshes", static_cast<size_t>(node_mesh)), "primitives"), "The fitted mesh has a primitive whose mode is not TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN.");
  int64_t skin = -1;
  const size_t skin_count = c.facts.skin_joints.size();
  if (c.props.index(e, ptr, "skin", true, skin_count, skin)) {
    m.skin = static_cast<int>(skin);
    if (node_skin >= 0 && skin != node_skin)
      c.report.add("TSK_SKIN_MISMATCH", pointer_join(ptr, "skin"), "The extension names skin " + std::to_string(skin) + ", the node uses skin " + std::to_string(node_skin) + ".");
  }
  const std::vector<int64_t>* skin_joints = skin >= 0 && !c.facts.skin_joints[static_cast<size_t>(skin)].empty() ? &c.facts.skin_joints[static_cast<size_t>(skin)] : nullptr;

  // Torque.
  if (const json* torque = c.props.object(e, ptr, "torque", true)) {
    const std::string tp = pointer_join(ptr, "torque");
    unknown_properties(*torque, tp, {"joint", "min", "max", "unit"}, c.report);
    int64_t joint;
    if (c.props.index(*torque, tp, "joint", true, c.facts.node_count, joint)) {
      m.torque_node = static_cast<int>(joint);
      if (skin_joints && !contains(*skin_joints, joint))
        c.report.add("TSK_TORQUE_JOINT_NOT_IN_SKIN", pointer_join(tp, "joint"), "Node " + std::to_string(joint) + " is not a joint of skin " + std::to_string(skin) + ".");
    }
    const bool lo = c.props.number(*torque, tp, "min", true, m.torque_min);
    const bool hi = c.props.number(*torque, tp, "max", true, m.torque_max);
    if (lo && hi && !(m.torque_min < m.torque_max))
      c.report.add("TSK_TORQUE_RANGE_EMPTY", tp, "min (" + std::to_string(m.torque_min) + ") must be smaller than max (" + std::to_string(m.torque_max) + ").");
    c.props.string(*torque, tp, "unit", false, m.torque_unit);
  }
  // Features.
  int64_t joints = -1;
  if (const json* features = c.props.object(e, ptr, "features", true)) {
    const std::string fp = pointer_join(ptr, "features");
    unknown_properties(*features, fp, {"terms", "joints", "restRotations"}, c.report);
    std::string terms;
    bool terms_ok = c.props.string(*features, fp, "terms", true, terms);
    if (terms_ok && terms != "quadratic") {
      c.report.add("TSK_FEATURE_TERMS_UNSUPPORTED", pointer_join(fp, "terms"), "features.terms is \"" + terms + "\"; layout version 1 defines only \"quadratic\".");
      terms_ok = false;
    }
    const json* js = c.props.array(*features, fp, "joints", true);
    const json* rots = c.props.array(*features, fp, "restRotations", true);
    bool ok = js && rots && terms_ok;
    if (js && js->empty()) {
      c.report.add("EMPTY_ENTITY", pointer_join(fp, "joints"), "Entity cannot be empty: a model has at least one feature joint.");
      ok = false;
    }
    if (js && rots && js->size() != rots->size()) {
      c.report.add("TSK_ARRAY_LENGTH_INVALID", pointer_join(fp, "restRotations"), "restRotations has " + std::to_string(rots->size()) + " entries, joints " + std::to_string(js->size()) + "; they must match.");
      ok = false;
    }
    std::set<int64_t> seen;
    for (size_t i = 0; js && i < js->size(); ++i) {
      int64_t j;
      const std::string p = pointer_join(pointer_join(fp, "joints"), i);
      if (!c.props.as_integer((*js)[i], p, j)) {
        ok = false;
      } else if (j < 0 || static_cast<size_t>(j) >= c.facts.node_count) {
        c.report.add("UNRESOLVED_REFERENCE", p, "Unresolved reference: " + std::to_string(j) + " (there are " + std::to_string(c.facts.node_count) + " nodes).");
        ok = false;
      } else if (!seen.insert(j).second) {
        c.report.add("DUPLICATE_ELEMENTS", p, "Duplicate element: feature joint " + std::to_string(j) + ".");
        ok = false;
      } else {
        if (skin_joints && !contains(*skin_joints, j))
          c.report.add("TSK_FEATURE_JOINT_NOT_IN_SKIN", p, "Node " + std::to_string(j) + " is not a joint of skin " + std::to_string(skin) + ".");
        m.feature_nodes.push_back(static_cast<int>(j));
      }
    }
    for (size_t i = 0; rots && i < rots->size(); ++i) {
      const json& q = (*rots)[i];
      const std::string p = pointer_join(pointer_join(fp, "restRotations"), i);
      if (!q.is_array()) {
        c.props.mismatch(q, p, "array");
        ok = false;
        continue;
      }
      if (q.size() != 4) {
        c.report.add("ARRAY_LENGTH_NOT_IN_LIST", p, "Invalid array length " + std::to_string(q.size()) + ". Valid lengths are: (4): a quaternion [x, y, z, w].");
        ok = false;
        continue;
      }
      double v[4];
      bool numbers = true;
      for (int k = 0; k < 4; ++k) numbers = c.props.as_number(q[k], pointer_join(p, k), v[k]) && numbers;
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
        c.report.add("TSK_QUATERNION_NOT_UNIT", p, "The rest rotation has length " + std::to_string(std::sqrt(norm2)) + "; it must be a unit quaternion (within 1e-5).");
        ok = false;
        continue;
      }
      m.feature_rest_rotation.push_back(Quat(v[3], v[0], v[1], v[2]));
    }
    if (ok) joints = static_cast<int64_t>(m.feature_nodes.size());
  }
  // Blend polynomials.
  if (const json* blend = c.props.object(e, ptr, "blend", true)) {
    const std::string bp = pointer_join(ptr, "blend");
    unknown_properties(*blend, bp, {"rotation", "scaleShear"}, c.report);
    for (const char* key : {"rotation", "scaleShear"}) {
      const json* coeffs = c.props.array(*blend, bp, key, true);
      if (!coeffs) continue;
      const std::string p = pointer_join(bp, key);
      if (coeffs->empty() || coeffs->size() > 4)
        c.report.add("TSK_ARRAY_LENGTH_INVALID", p, "The polynomial has " + std::to_string(coeffs->size()) + " coefficients; it must have 1 to 4 (degree 0 to 3).");
      std::vector<double>& out_c = std::string(key) == "rotation" ? m.rotation_blend : m.scale_blend;
      for (size_t i = 0; i < coeffs->size(); ++i) {
        double v;
        if (c.props.as_number((*coeffs)[i], pointer_join(p, i), v)) out_c.push_back(v);
      }
    }
  }
  check_surface(c, e, ptr, mesh, node_json.contains("weights") ? &node_json["weights"] : nullptr, node_mesh, out);
  check_poisson(c, e, ptr, out);
  check_predictors(c, e, ptr, joints, out);
}

// TSK_torque_skinning anywhere but in a node's extensions.
void find_misplaced(const json& v, const std::string& ptr, Collector& report) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      const std::string p = pointer_join(ptr, it.key());
      if (it.key() == "extensions" && it.value().is_object()) {
        for (auto e = it.value().begin(); e != it.value().end(); ++e) {
          if (e.key() == kName)
            report.add("UNEXPECTED_EXTENSION_OBJECT", pointer_join(p, e.key()), "Unexpected location for this extension: TSK_torque_skinning belongs on a node.");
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
  Context c{doc, data, facts, report, Props(report), AccessorProps(data, Props(report))};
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
      if (it.key() == "extensions") find_misplaced(json{{"extensions", it.value()}}, "", report);
      else find_misplaced(it.value(), pointer_join("", it.key()), report);
    }
  }
  std::vector<int64_t> nodes;
  for (size_t i = 0; i < facts.node_count; ++i) {
    const json& n = doc["nodes"][i];
    if (n.is_object() && n.contains("extensions") && n["extensions"].is_object() && n["extensions"].contains(kName)) nodes.push_back(static_cast<int64_t>(i));
  }
  if (nodes.empty()) {
    report.add("TSK_EXTENSION_MISSING", doc.contains("nodes") ? "/nodes" : "", "No node carries TSK_torque_skinning: this is not a fitted asset (run `torqueskin fit`).");
    return found;
  }
  if (nodes.size() > 1)
    report.add("TSK_EXTENSION_MULTIPLE", pointer_join(pointer_join(pointer_join("/nodes", static_cast<size_t>(nodes[1])), "extensions"), kName),
               std::to_string(nodes.size()) + " nodes carry TSK_torque_skinning; torqueskin's commands read an asset with one.");
  // Declaration.
  bool declared = false;
  if (const json* used = c.props.array(doc, "", "extensionsUsed", false))
    for (const json& u : *used) declared = declared || (u.is_string() && u.get<std::string>() == kName);
  if (const json* required = c.props.array(doc, "", "extensionsRequired", false))
    for (size_t i = 0; i < required->size(); ++i)
      if ((*required)[i].is_string() && (*required)[i].get<std::string>() == kName)
        report.add("TSK_EXTENSION_REQUIRED", pointer_join("/extensionsRequired", i), "TSK_torque_skinning is required, so loaders without it refuse the asset although its plain skin is a valid fallback.");
  for (int64_t n : nodes) {
    ExtensionFinding f;
    f.node = n;
    f.pointer = pointer_join(pointer_join(pointer_join("/nodes", static_cast<size_t>(n)), "extensions"), kName);
    if (!declared) report.add("UNDECLARED_EXTENSION", f.pointer, "Extension was not declared in extensionsUsed.");
    check_one(c, n, f);
    found.push_back(std::move(f));
  }
  return found;
}

}  // namespace tsk::lint
