#include "extension/tsk_extension.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>

#include "io/accessor.h"

namespace tsk {

namespace {

std::vector<float> as_floats(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

}  // namespace

void write_tsk_extension(ojson& doc, GltfBuilder& b, const TorqueModel& m) {
  const size_t na = m.active_triangles.size();
  ojson ext;
  ext["version"] = TorqueModel::kVersion;
  ext["formulation"] = formulation_name(m.formulation);
  ext["skin"] = m.skin;
  ext["torque"] = {{"joint", m.torque_node}, {"min", m.torque_min}, {"max", m.torque_max}, {"unit", m.torque_unit}};
  ojson rest_rotations = ojson::array();
  for (const Quat& q : m.feature_rest_rotation)
    rest_rotations.push_back({static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), static_cast<float>(q.w())});
  ext["features"] = {{"terms", "quadratic"}, {"joints", m.feature_nodes}, {"restRotations", rest_rotations}};
  ext["blend"] = {{"rotation", as_floats(m.rotation_blend)}, {"scaleShear", as_floats(m.scale_blend)}};

  std::vector<uint32_t> tris;
  tris.reserve(3 * m.triangles.size());
  for (const Triangle& t : m.triangles) tris.insert(tris.end(), t.begin(), t.end());
  ext["surface"] = {{"vertexCount", m.welded_count()},
                    {"weldMap", b.add_uint32(m.weld_map, "SCALAR")},
                    {"representatives", b.add_uint32(m.representative, "SCALAR")},
                    {"restPositions", b.add_floats(m.rest_positions, "VEC3")},
                    {"triangles", b.add_uint32(tris, "SCALAR")}};
  ojson poisson = {{"freeVertices", b.add_uint32(m.free_vertices, "SCALAR")},
                   {"activeTriangles", b.add_uint32(m.active_triangles, "SCALAR")},
                   {"areas", b.add_floats(m.area, "SCALAR")},
                   {"incidenceOffsets", b.add_uint32(m.incidence_offset, "SCALAR")},
                   {"incidenceTriangles", b.add_uint32(m.incidence_triangle, "SCALAR")},
                   {"incidenceCorners", b.add_uint8(m.incidence_corner, "SCALAR")}};
  poisson["factor"] = {{"size", m.factor_n},
                       {"permutation", b.add_uint32(m.factor_perm, "SCALAR")},
                       {"columnPointers", b.add_uint32(m.factor_col_ptr, "SCALAR")},
                       {"rowIndices", b.add_uint32(m.factor_row_index, "SCALAR")},
                       {"values", b.add_floats(m.factor_values, "SCALAR")}};
  ext["poisson"] = poisson;
  ojson predictors = {{"featureCount", m.feature_count()},
                      {"restFrameInverses", b.add_floats(m.rest_frame_inverse, "MAT3")},
                      {"min", b.add_floats(m.predictor_min, "SCALAR")},
                      {"max", b.add_floats(m.predictor_max, "SCALAR")}};
  if (m.formulation == Formulation::Paper)
    predictors["frames"] = {{"nodes", m.frame_nodes}, {"triangleFrames", b.add_uint16(m.triangle_frame, "SCALAR")}};
  (void)na;
  ext["predictors"] = predictors;

  ojson& node = doc["nodes"][m.mesh_node];
  node["extensions"][kExtensionName] = ext;
  if (!doc.contains("extensionsUsed")) doc["extensionsUsed"] = ojson::array();
  auto& used = doc["extensionsUsed"];
  if (std::find(used.begin(), used.end(), kExtensionName) == used.end()) used.push_back(kExtensionName);
}

std::vector<int> nodes_with_tsk_extension(const tinygltf::Model& asset) {
  std::vector<int> out;
  for (size_t i = 0; i < asset.nodes.size(); ++i)
    if (asset.nodes[i].extensions.count(kExtensionName)) out.push_back(static_cast<int>(i));
  return out;
}

namespace {

// Typed access to the extension's JSON with pointer-precise errors.
struct Reader {
  const tinygltf::Model& asset;
  std::string file;
  std::string base;  // JSON pointer of the extension object

  [[noreturn]] void fail(const std::string& ptr, const std::string& what) const { throw Error(file + ": " + base + ptr + ": " + what); }

  const tinygltf::Value& get(const tinygltf::Value& obj, const std::string& ptr, const std::string& key) const {
    if (!obj.IsObject() || !obj.Has(key)) fail(ptr + "/" + key, "required");
    return obj.Get(key);
  }
  double number(const tinygltf::Value& obj, const std::string& ptr, const std::string& key) const {
    const auto& v = get(obj, ptr, key);
    if (!v.IsNumber()) fail(ptr + "/" + key, "must be a number");
    const double d = v.GetNumberAsDouble();
    if (!std::isfinite(d)) fail(ptr + "/" + key, "must be finite");
    return d;
  }
  int integer(const tinygltf::Value& obj, const std::string& ptr, const std::string& key) const {
    const auto& v = get(obj, ptr, key);
    if (!v.IsInt() && !(v.IsNumber() && std::floor(v.GetNumberAsDouble()) == v.GetNumberAsDouble())) fail(ptr + "/" + key, "must be an integer");
    return v.IsInt() ? v.Get<int>() : static_cast<int>(v.GetNumberAsDouble());
  }
  std::vector<double> numbers(const tinygltf::Value& obj, const std::string& ptr, const std::string& key) const {
    const auto& v = get(obj, ptr, key);
    if (!v.IsArray()) fail(ptr + "/" + key, "must be an array of numbers");
    std::vector<double> out;
    for (size_t i = 0; i < v.ArrayLen(); ++i) {
      if (!v.Get(static_cast<int>(i)).IsNumber()) fail(ptr + "/" + key + "/" + std::to_string(i), "must be a number");
      out.push_back(v.Get(static_cast<int>(i)).GetNumberAsDouble());
    }
    return out;
  }
  int accessor(const tinygltf::Value& obj, const std::string& ptr, const std::string& key, size_t expected_count, int component_type,
               const std::string& type) const {
    const int a = integer(obj, ptr, key);
    if (a < 0 || a >= static_cast<int>(asset.accessors.size())) fail(ptr + "/" + key, "accessor " + std::to_string(a) + " does not exist");
    const auto& acc = asset.accessors[a];
    if (acc.componentType != component_type) fail(ptr + "/" + key, "accessor " + std::to_string(a) + " has the wrong componentType");
    const int want_type = type == "SCALAR" ? TINYGLTF_TYPE_SCALAR : type == "VEC3" ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_MAT3;
    if (acc.type != want_type) fail(ptr + "/" + key, "accessor " + std::to_string(a) + " must be " + type);
    if (expected_count != static_cast<size_t>(-1) && acc.count != expected_count)
      fail(ptr + "/" + key, "accessor " + std::to_string(a) + " has count " + std::to_string(acc.count) + ", expected " + std::to_string(expected_count));
    return a;
  }
  std::vector<uint32_t> uints(const tinygltf::Value& obj, const std::string& ptr, const std::string& key, size_t count, int ct = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) const {
    const int a = accessor(obj, ptr, key, count, ct, "SCALAR");
    return read_accessor_as_uint(asset, a, file + ": " + base + ptr + "/" + key);
  }
  std::vector<float> floats(const tinygltf::Value& obj, const std::string& ptr, const std::string& key, size_t count, const std::string& type) const {
    const int a = accessor(obj, ptr, key, count, TINYGLTF_COMPONENT_TYPE_FLOAT, type);
    const auto d = read_accessor_as_double(asset, a, file + ": " + base + ptr + "/" + key);
    std::vector<float> out(d.begin(), d.end());
    for (size_t i = 0; i < out.size(); ++i)
      if (!std::isfinite(out[i])) fail(ptr + "/" + key, "element " + std::to_string(i) + " is not finite");
    return out;
  }
};

constexpr size_t kAny = static_cast<size_t>(-1);

}  // namespace

TorqueModel read_tsk_extension(const tinygltf::Model& asset, const std::string& file, int node) {
  const std::vector<int> nodes = nodes_with_tsk_extension(asset);
  if (node < 0) {
    if (nodes.empty()) throw Error(file + ": no node carries TSK_torque_skinning; run `torqueskin fit` to make one");
    if (nodes.size() > 1) throw Error(file + ": several nodes carry TSK_torque_skinning; choose one with --mesh");
    node = nodes[0];
  }
  Reader r{asset, file, "/nodes/" + std::to_string(node) + "/extensions/" + kExtensionName};
  const tinygltf::Value& e = asset.nodes[node].extensions.at(kExtensionName);
  if (!e.IsObject()) r.fail("", "must be an object");
  TorqueModel m;
  const int version = r.integer(e, "", "version");
  if (version != TorqueModel::kVersion)
    r.fail("/version", "layout version " + std::to_string(version) + " is not supported by this torqueskin (it reads version " + std::to_string(TorqueModel::kVersion) + ")");
  const auto& form = r.get(e, "", "formulation");
  if (!form.IsString() || (form.Get<std::string>() != "lbs-relative" && form.Get<std::string>() != "paper"))
    r.fail("/formulation", "must be \"lbs-relative\" or \"paper\"");
  m.formulation = form.Get<std::string>() == "paper" ? Formulation::Paper : Formulation::LbsRelative;
  m.mesh_node = node;
  m.skin = r.integer(e, "", "skin");
  if (m.skin != asset.nodes[node].skin) r.fail("/skin", "must equal the node's skin (" + std::to_string(asset.nodes[node].skin) + ")");
  if (m.skin < 0 || m.skin >= static_cast<int>(asset.skins.size())) r.fail("/skin", "the node carrying the extension must have a skin");
  const auto& torque = r.get(e, "", "torque");
  m.torque_node = r.integer(torque, "/torque", "joint");
  if (m.torque_node < 0 || m.torque_node >= static_cast<int>(asset.nodes.size())) r.fail("/torque/joint", "node does not exist");
  m.torque_min = r.number(torque, "/torque", "min");
  m.torque_max = r.number(torque, "/torque", "max");
  if (!(m.torque_min < m.torque_max)) r.fail("/torque", "min must be smaller than max");
  if (torque.Has("unit")) {
    if (!torque.Get("unit").IsString()) r.fail("/torque/unit", "must be a string such as \"N*m\"");
    m.torque_unit = torque.Get("unit").Get<std::string>();
  }
  const auto& skin_joints = asset.skins.at(m.skin).joints;
  auto is_skin_joint = [&](int n) { return std::find(skin_joints.begin(), skin_joints.end(), n) != skin_joints.end(); };
  if (!is_skin_joint(m.torque_node)) r.fail("/torque/joint", "node " + std::to_string(m.torque_node) + " is not a joint of the node's skin");

  const auto& features = r.get(e, "", "features");
  const auto& terms = r.get(features, "/features", "terms");
  if (!terms.IsString() || terms.Get<std::string>() != "quadratic") r.fail("/features/terms", "must be \"quadratic\" (the only layout of version 1)");
  const auto& joints = r.get(features, "/features", "joints");
  const auto& rots = r.get(features, "/features", "restRotations");
  if (!joints.IsArray() || !rots.IsArray() || joints.ArrayLen() != rots.ArrayLen())
    r.fail("/features", "joints and restRotations must be arrays of the same length");
  for (size_t i = 0; i < joints.ArrayLen(); ++i) {
    const auto& j = joints.Get(static_cast<int>(i));
    if (!j.IsInt() || j.Get<int>() < 0 || j.Get<int>() >= static_cast<int>(asset.nodes.size()))
      r.fail("/features/joints/" + std::to_string(i), "must be a node index");
    if (!is_skin_joint(j.Get<int>()) || std::find(m.feature_nodes.begin(), m.feature_nodes.end(), j.Get<int>()) != m.feature_nodes.end())
      r.fail("/features/joints/" + std::to_string(i), "must be a joint of the node's skin, listed once");
    m.feature_nodes.push_back(j.Get<int>());
    const auto& q = rots.Get(static_cast<int>(i));
    if (!q.IsArray() || q.ArrayLen() != 4) r.fail("/features/restRotations/" + std::to_string(i), "must be a quaternion [x, y, z, w]");
    double c[4];
    for (int k = 0; k < 4; ++k) {
      if (!q.Get(k).IsNumber()) r.fail("/features/restRotations/" + std::to_string(i), "must hold numbers");
      c[k] = static_cast<float>(q.Get(k).GetNumberAsDouble());
    }
    const Quat quat(c[3], c[0], c[1], c[2]);
    if (std::abs(quat.norm() - 1.0) > 1e-5) r.fail("/features/restRotations/" + std::to_string(i), "must be a unit quaternion");
    m.feature_rest_rotation.push_back(quat);
  }
  const auto& blend = r.get(e, "", "blend");
  m.rotation_blend = r.numbers(blend, "/blend", "rotation");
  m.scale_blend = r.numbers(blend, "/blend", "scaleShear");
  if (m.rotation_blend.empty() || m.rotation_blend.size() > 4) r.fail("/blend/rotation", "must hold 1 to 4 coefficients");
  if (m.scale_blend.empty() || m.scale_blend.size() > 4) r.fail("/blend/scaleShear", "must hold 1 to 4 coefficients");
  for (const auto* coeffs : {&m.rotation_blend, &m.scale_blend})
    for (double c : *coeffs)
      if (!std::isfinite(c) || std::abs(c) > 3.4028234663852886e38) r.fail("/blend", "coefficients must be finite float32 numbers");

  const auto& surface = r.get(e, "", "surface");
  const int nw = r.integer(surface, "/surface", "vertexCount");
  if (nw <= 0) r.fail("/surface/vertexCount", "must be positive");
  m.weld_map = r.uints(surface, "/surface", "weldMap", kAny);
  m.gltf_vertex_count = static_cast<uint32_t>(m.weld_map.size());
  for (size_t i = 0; i < m.weld_map.size(); ++i)
    if (m.weld_map[i] >= static_cast<uint32_t>(nw)) r.fail("/surface/weldMap", "element " + std::to_string(i) + " is out of range");
  m.representative = r.uints(surface, "/surface", "representatives", nw);
  for (size_t i = 0; i < m.representative.size(); ++i)
    if (m.representative[i] >= m.gltf_vertex_count || m.weld_map[m.representative[i]] != i)
      r.fail("/surface/representatives", "element " + std::to_string(i) + " is not a glTF vertex welded to it");
  m.rest_positions = r.floats(surface, "/surface", "restPositions", nw, "VEC3");
  const auto tris = r.uints(surface, "/surface", "triangles", kAny);
  if (tris.size() % 3 != 0) r.fail("/surface/triangles", "count must be a multiple of 3");
  for (size_t t = 0; t < tris.size() / 3; ++t) {
    const Triangle tri{tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]};
    for (uint32_t v : tri)
      if (v >= static_cast<uint32_t>(nw)) r.fail("/surface/triangles", "triangle " + std::to_string(t) + " names vertex " + std::to_string(v) + ", out of range");
    m.triangles.push_back(tri);
  }

  const auto& poisson = r.get(e, "", "poisson");
  m.free_vertices = r.uints(poisson, "/poisson", "freeVertices", kAny);
  const size_t nf = m.free_vertices.size();
  for (size_t i = 0; i < nf; ++i)
    if (m.free_vertices[i] >= static_cast<uint32_t>(nw) || (i && m.free_vertices[i] <= m.free_vertices[i - 1]))
      r.fail("/poisson/freeVertices", "must be ascending welded vertex indices (element " + std::to_string(i) + ")");
  m.active_triangles = r.uints(poisson, "/poisson", "activeTriangles", kAny);
  const size_t na = m.active_triangles.size();
  for (size_t i = 0; i < na; ++i)
    if (m.active_triangles[i] >= m.triangles.size() || (i && m.active_triangles[i] <= m.active_triangles[i - 1]))
      r.fail("/poisson/activeTriangles", "must be ascending triangle indices in range (element " + std::to_string(i) + ")");
  m.area = r.floats(poisson, "/poisson", "areas", na, "SCALAR");
  for (size_t i = 0; i < na; ++i)
    if (!(m.area[i] > 0.f)) r.fail("/poisson/areas", "element " + std::to_string(i) + " must be positive");
  m.incidence_offset = r.uints(poisson, "/poisson", "incidenceOffsets", nf + 1);
  const size_t ni = m.incidence_offset.empty() ? 0 : m.incidence_offset.back();
  for (size_t i = 0; i + 1 < m.incidence_offset.size(); ++i)
    if (m.incidence_offset[i] > m.incidence_offset[i + 1]) r.fail("/poisson/incidenceOffsets", "must be non-decreasing");
  if (!m.incidence_offset.empty() && m.incidence_offset[0] != 0) r.fail("/poisson/incidenceOffsets", "must start at 0");
  m.incidence_triangle = r.uints(poisson, "/poisson", "incidenceTriangles", ni);
  const auto corners = r.uints(poisson, "/poisson", "incidenceCorners", ni, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
  for (size_t f = 0; f < nf; ++f)
    for (uint32_t i = m.incidence_offset[f]; i < m.incidence_offset[f + 1]; ++i) {
      if (m.incidence_triangle[i] >= na || corners[i] > 2 || m.triangles[m.active_triangles[m.incidence_triangle[i]]][corners[i]] != m.free_vertices[f])
        r.fail("/poisson/incidenceTriangles", "entry " + std::to_string(i) + " does not name a triangle corner at its free vertex");
    }
  m.incidence_corner.assign(corners.begin(), corners.end());
  const auto& factor = r.get(poisson, "/poisson", "factor");
  m.factor_n = static_cast<uint32_t>(r.integer(factor, "/poisson/factor", "size"));
  if (m.factor_n != nf) r.fail("/poisson/factor/size", "must equal the number of free vertices (" + std::to_string(nf) + ")");
  m.factor_perm = r.uints(factor, "/poisson/factor", "permutation", nf);
  {
    std::vector<char> seen(nf, 0);
    for (uint32_t p : m.factor_perm) {
      if (p >= nf || seen[p]) r.fail("/poisson/factor/permutation", "is not a permutation of 0.." + std::to_string(nf ? nf - 1 : 0));
      seen[p] = 1;
    }
  }
  m.factor_col_ptr = r.uints(factor, "/poisson/factor", "columnPointers", nf + 1);
  if (m.factor_col_ptr.empty() || m.factor_col_ptr[0] != 0) r.fail("/poisson/factor/columnPointers", "must start at 0");
  for (size_t c = 0; c + 1 < m.factor_col_ptr.size(); ++c)
    if (m.factor_col_ptr[c] > m.factor_col_ptr[c + 1]) r.fail("/poisson/factor/columnPointers", "must be non-decreasing");
  const size_t nnz = m.factor_col_ptr.back();
  m.factor_row_index = r.uints(factor, "/poisson/factor", "rowIndices", nnz);
  m.factor_values = r.floats(factor, "/poisson/factor", "values", nnz, "SCALAR");
  for (size_t c = 0; c < nf; ++c) {
    const uint32_t b0 = m.factor_col_ptr[c], b1 = m.factor_col_ptr[c + 1];
    if (b0 >= b1 || b1 > nnz || m.factor_row_index[b0] != c || !(m.factor_values[b0] > 0.f))
      r.fail("/poisson/factor", "column " + std::to_string(c) + " must start with a positive diagonal entry");
    for (uint32_t i = b0 + 1; i < b1; ++i)
      if (m.factor_row_index[i] <= m.factor_row_index[i - 1] || m.factor_row_index[i] >= nf)
        r.fail("/poisson/factor/rowIndices", "column " + std::to_string(c) + " must have ascending rows below the diagonal");
  }

  const auto& predictors = r.get(e, "", "predictors");
  const int F = r.integer(predictors, "/predictors", "featureCount");
  if (F != m.feature_count()) r.fail("/predictors/featureCount", "must be 9 × #features/joints + 1 = " + std::to_string(m.feature_count()));
  m.rest_frame_inverse = r.floats(predictors, "/predictors", "restFrameInverses", na, "MAT3");
  m.predictor_min = r.floats(predictors, "/predictors", "min", 9 * static_cast<size_t>(F) * na, "SCALAR");
  m.predictor_max = r.floats(predictors, "/predictors", "max", 9 * static_cast<size_t>(F) * na, "SCALAR");
  if (m.formulation == Formulation::Paper) {
    const auto& frames = r.get(predictors, "/predictors", "frames");
    for (double n : r.numbers(frames, "/predictors/frames", "nodes")) {
      if (n < -1 || n >= static_cast<double>(asset.nodes.size()) || n != std::floor(n)) r.fail("/predictors/frames/nodes", "must hold node indices or -1");
      m.frame_nodes.push_back(static_cast<int>(n));
    }
    const auto tf = r.uints(frames, "/predictors/frames", "triangleFrames", na, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    for (uint32_t f : tf) {
      if (f >= m.frame_nodes.size()) r.fail("/predictors/frames/triangleFrames", "index out of range");
      m.triangle_frame.push_back(static_cast<uint16_t>(f));
    }
  }
  return m;
}

}  // namespace tsk
