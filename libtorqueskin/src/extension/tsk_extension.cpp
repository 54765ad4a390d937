#include "extension/tsk_extension.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>

#include "extension/extension_reader.h"
#include "io/accessor.h"

namespace tsk {

namespace {

std::vector<float> as_floats(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

}  // namespace

void write_tsk_extension(ojson& doc, GltfBuilder& b, const TorqueModel& m) {
  const size_t na = m.active_triangles.size();
  ojson ext;
  const bool several = m.several_channels();
  ext["version"] = several ? TorqueModel::kChannelsVersion : TorqueModel::kVersion;
  ext["formulation"] = formulation_name(m.formulation);
  ext["skin"] = m.skin;
  if (!several) ext["torque"] = {{"joint", m.torque_node}, {"min", m.torque_min}, {"max", m.torque_max}, {"unit", m.torque_unit}};
  ojson rest_rotations = ojson::array();
  for (const Quat& q : m.feature_rest_rotation)
    rest_rotations.push_back({static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), static_cast<float>(q.w())});
  ext["features"] = {{"terms", "quadratic"}, {"joints", m.feature_nodes}, {"restRotations", rest_rotations}};
  if (!several) ext["blend"] = {{"rotation", as_floats(m.rotation_blend)}, {"scaleShear", as_floats(m.scale_blend)}};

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
                      {"min", b.add_floats(m.predictor_min, "SCALAR")}};
  if (!several) predictors["max"] = b.add_floats(m.predictor_max, "SCALAR");
  if (m.formulation == Formulation::Paper)
    predictors["frames"] = {{"nodes", m.frame_nodes}, {"triangleFrames", b.add_uint16(m.triangle_frame, "SCALAR")}};
  (void)na;
  ext["predictors"] = predictors;
  if (several) {
    ojson torques = ojson::array();
    for (const TorqueChannel& c : m.channels)
      torques.push_back({{"joint", c.node},
                         {"min", c.min},
                         {"max", c.max},
                         {"unit", c.unit},
                         {"blend", {{"rotation", as_floats(c.rotation_blend)}, {"scaleShear", as_floats(c.scale_blend)}}},
                         {"triangles", b.add_uint32(c.triangles, "SCALAR")},
                         {"predictors", b.add_floats(c.predictor_delta, "SCALAR")}});
    ext["torques"] = torques;
  }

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

// tinygltf's copy of the extension as JSON, for the reader (numbers keep tinygltf's int/real split,
// as nlohmann parses them).
nlohmann::json to_json(const tinygltf::Value& v) {
  if (v.IsObject()) {
    nlohmann::json o = nlohmann::json::object();
    for (const std::string& k : v.Keys()) o[k] = to_json(v.Get(k));
    return o;
  }
  if (v.IsArray()) {
    nlohmann::json a = nlohmann::json::array();
    for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(to_json(v.Get(static_cast<int>(i))));
    return a;
  }
  if (v.IsBool()) return v.Get<bool>();
  if (v.IsInt()) return v.Get<int>();
  if (v.IsReal()) return v.Get<double>();
  if (v.IsString()) return v.Get<std::string>();
  return nullptr;
}

// The reader's view of a tinygltf model (what tinygltf parsed; accessor data read by io/accessor.h,
// which throws naming the accessor when its bytes are not there).
class TinyHost : public ExtensionHost {
 public:
  TinyHost(const tinygltf::Model& asset, const std::string& file) : asset_(asset), file_(file) {
    for (const auto& s : asset.skins) skin_joints_.emplace_back(s.joints.begin(), s.joints.end());
  }
  size_t node_count() const override { return asset_.nodes.size(); }
  int64_t node_mesh(int64_t node) const override {
    const int mesh = asset_.nodes[static_cast<size_t>(node)].mesh;
    return mesh >= 0 && mesh < static_cast<int>(asset_.meshes.size()) ? mesh : -1;
  }
  int64_t node_skin(int64_t node) const override {
    const int skin = asset_.nodes[static_cast<size_t>(node)].skin;
    return skin >= 0 && skin < static_cast<int>(asset_.skins.size()) ? skin : -1;
  }
  bool node_has(int64_t node, const char* key) const override {
    const auto& n = asset_.nodes[static_cast<size_t>(node)];
    return std::string(key) == "mesh" ? n.mesh >= 0 : std::string(key) == "skin" ? n.skin >= 0 : false;
  }
  size_t skin_count() const override { return asset_.skins.size(); }
  const std::vector<int64_t>* skin_joints(int64_t skin) const override {
    const auto& j = skin_joints_[static_cast<size_t>(skin)];
    return j.empty() ? nullptr : &j;
  }
  int64_t mesh_vertex_count(int64_t mesh) const override {
    int64_t n = 0;
    for (const auto& p : asset_.meshes[static_cast<size_t>(mesh)].primitives) {
      const auto it = p.attributes.find("POSITION");
      if (it == p.attributes.end() || it->second < 0 || it->second >= static_cast<int>(asset_.accessors.size())) return -1;
      n += static_cast<int64_t>(asset_.accessors[static_cast<size_t>(it->second)].count);
    }
    return n;
  }
  bool mesh_not_triangles(int64_t mesh) const override {
    for (const auto& p : asset_.meshes[static_cast<size_t>(mesh)].primitives)
      if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          p.mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return true;
    return false;
  }
  size_t accessor_count() const override { return asset_.accessors.size(); }
  const ExtensionAccessor* accessor(int64_t index) const override {
    if (index < 0 || static_cast<size_t>(index) >= asset_.accessors.size()) return nullptr;
    const tinygltf::Accessor& a = asset_.accessors[static_cast<size_t>(index)];
    ExtensionAccessor& e = cache_;
    const char* type = a.type == TINYGLTF_TYPE_SCALAR ? "SCALAR"
                       : a.type == TINYGLTF_TYPE_VEC2 ? "VEC2"
                       : a.type == TINYGLTF_TYPE_VEC3 ? "VEC3"
                       : a.type == TINYGLTF_TYPE_VEC4 ? "VEC4"
                       : a.type == TINYGLTF_TYPE_MAT2 ? "MAT2"
                       : a.type == TINYGLTF_TYPE_MAT3 ? "MAT3"
                       : a.type == TINYGLTF_TYPE_MAT4 ? "MAT4"
                                                      : "";
    e.valid = *type && a.componentType >= TINYGLTF_COMPONENT_TYPE_BYTE && a.componentType <= TINYGLTF_COMPONENT_TYPE_FLOAT &&
              a.componentType != TINYGLTF_COMPONENT_TYPE_INT;
    e.component_type = a.componentType;
    e.type = type;
    e.count = a.count;
    e.normalized = a.normalized;
    e.sparse = a.sparse.isSparse;
    const bool view = a.bufferView >= 0 && a.bufferView < static_cast<int>(asset_.bufferViews.size());
    e.view_has_stride = view && asset_.bufferViews[static_cast<size_t>(a.bufferView)].byteStride != 0;
    e.view_has_target = view && asset_.bufferViews[static_cast<size_t>(a.bufferView)].target != 0;
    e.usable = true;  // read_accessor_as_* throws otherwise
    return &e;
  }
  bool read_uints(int64_t index, std::vector<uint32_t>& out) const override {
    out = read_accessor_as_uint(asset_, static_cast<int>(index), file_ + ": /accessors/" + std::to_string(index));
    return true;
  }
  bool read_doubles(int64_t index, std::vector<double>& out) const override {
    out = read_accessor_as_double(asset_, static_cast<int>(index), file_ + ": /accessors/" + std::to_string(index));
    return true;
  }
  bool numbers_prechecked() const override { return false; }

 private:
  const tinygltf::Model& asset_;
  const std::string& file_;
  std::vector<std::vector<int64_t>> skin_joints_;
  mutable ExtensionAccessor cache_;
};

}  // namespace

TorqueModel read_tsk_extension(const tinygltf::Model& asset, const std::string& file, int node) {
  const std::vector<int> nodes = nodes_with_tsk_extension(asset);
  if (node < 0) {
    if (nodes.empty()) throw Error(file + ": no node carries TSK_torque_skinning; run `torqueskin fit` to make one");
    if (nodes.size() > 1) throw Error(file + ": several nodes carry TSK_torque_skinning; pass the name or index of the node to read");
    node = nodes[0];
  }
  if (node >= static_cast<int>(asset.nodes.size()) || !asset.nodes[node].extensions.count(kExtensionName))
    throw Error(file + ": node " + std::to_string(node) + " does not carry TSK_torque_skinning; run `torqueskin fit` to make one");
  const std::string pointer = "/nodes/" + std::to_string(node) + "/extensions/" + kExtensionName;
  ThrowingSink sink(file);
  ExtensionRead read = read_extension(to_json(asset.nodes[node].extensions.at(kExtensionName)), pointer, node, TinyHost(asset, file), sink);
  // Every rule that fails reports an error, which throws; this is the guard for a rule that does not.
  if (!read.all_ok()) throw Error(file + ": " + pointer + ": cannot be read; run `torqueskin lint " + file + "` for the details");
  return std::move(read.model);
}

}  // namespace tsk
