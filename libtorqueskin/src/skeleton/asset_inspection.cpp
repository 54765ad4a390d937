#include "skeleton/asset_inspection.h"

#include <tiny_gltf.h>

#include <algorithm>

#include "extension/mesh_consistency.h"
#include "extension/tsk_extension.h"
#include "io/accessor.h"
#include "io/gltf_load.h"
#include "issues/issue_sink.h"
#include "mesh/weld.h"
#include "skeleton/morph_weights.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

namespace {

const char* component_name(int ct) {
  const char* name = gltf_component_name(ct);
  return name ? name : "?";
}

void inspect_mesh(const tinygltf::Model& model, const Skeleton& sk, int node, const std::string& file, InspectedMesh& m,
                  std::vector<std::string>& warnings) {
  const auto& n = model.nodes[node];
  m.node = node;
  m.mesh = n.mesh;
  m.skin = n.skin;
  m.label = sk.label(node);
  m.root = sk.parent[node] < 0;
  if (m.mesh >= 0 && m.mesh < static_cast<int>(model.meshes.size())) {
    const auto& mesh = model.meshes[m.mesh];
    m.mesh_name = mesh.name;
    m.primitives = mesh.primitives.size();
    std::vector<std::string> attrs;
    for (const auto& p : mesh.primitives) {
      if (p.extensions.count("KHR_draco_mesh_compression")) ++m.draco_primitives;
      if (p.indices < 0) ++m.non_indexed_primitives;
      m.morph_targets = std::max(m.morph_targets, p.targets.size());
      for (const auto& [name, acc] : p.attributes) {
        if (std::find(attrs.begin(), attrs.end(), name) == attrs.end()) attrs.push_back(name);
        if (acc < 0 || acc >= static_cast<int>(model.accessors.size())) continue;
        const int ct = model.accessors[acc].componentType;
        const bool core_int = name.rfind("JOINTS_", 0) == 0;  // JOINTS are integers in core glTF
        if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && !core_int) {
          const std::string q = name + " " + component_name(ct) + (model.accessors[acc].normalized ? " normalized" : "");
          if (std::find(m.quantized_attributes.begin(), m.quantized_attributes.end(), q) == m.quantized_attributes.end())
            m.quantized_attributes.push_back(q);
        }
        if (name.rfind("JOINTS_", 0) == 0) m.joint_sets = std::max<size_t>(m.joint_sets, std::stoul("0" + name.substr(7)) + 1);
      }
    }
    std::sort(attrs.begin(), attrs.end());
    m.attributes = attrs;
    m.morph_weights = instance_morph_weights(n.weights, mesh.weights);
  }
  MeshGeometry g;
  try {
    g = read_mesh_geometry(model, node, file);
  } catch (const Error& e) {
    m.error = e.what();
    return;
  }
  m.vertices = g.vertex_count();
  m.triangles = g.triangles.size();
  m.renormalized_vertices = g.renormalized_vertices;
  if (g.renormalized_vertices)
    warnings.push_back(file + ": mesh node " + m.label + ": " + std::to_string(g.renormalized_vertices) +
                       " vertices had skin weights not summing to 1; renormalized");
  const WeldedMesh w = weld_vertices(g.positions, g.triangles);
  m.welded_vertices = w.size();
  m.welded_triangles = w.triangles.size();
  m.collapsed_triangles = w.collapsed_triangles;
  {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& p : g.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    m.weld_tolerance = g.positions.empty() ? 0.0 : 1e-6 * (hi - lo).norm();  // weld_vertices' default
  }
  {
    std::vector<Mat4> world;
    compute_world(sk, sk.rest_local, world);
    const std::vector<Vec3> rest = world_positions(g, sk, world);
    if (!rest.empty()) {
      Vec3 lo = rest[0], hi = rest[0];
      for (const Vec3& p : rest) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      m.rest_min = {lo.x(), lo.y(), lo.z()};
      m.rest_max = {hi.x(), hi.y(), hi.z()};
    }
  }
  if (m.non_indexed_primitives && m.welded_vertices < m.vertices)
    warnings.push_back(file + ": mesh node " + m.label + ": non-indexed geometry, " + std::to_string(m.vertices) +
                       " vertices welded by position into " + std::to_string(m.welded_vertices));
  // A fitted asset another tool edited after the fit (a vertex reorder, altered indices) is refused
  // by every command that loads it: inspect reports the same error, after the description.
  if (n.extensions.count("TSK_torque_skinning")) {
    try {
      const TorqueModel fitted = read_tsk_extension(model, file, node);
      Skeleton posed = sk;
      posed.skin_joints = g.joints;
      ThrowingSink stale(file);
      check_extension_against_mesh(fitted, g, posed, "/nodes/" + std::to_string(node) + "/extensions/TSK_torque_skinning", stale);
    } catch (const Error& e) {
      m.error = e.what();
    }
  }
  if (g.skin < 0) return;
  m.influence_histogram.assign(1, 0);
  size_t total = 0;
  for (size_t i = 0; i < g.vertex_count(); ++i) {
    const size_t k = g.influence_offset[i + 1] - g.influence_offset[i];
    if (k >= m.influence_histogram.size()) m.influence_histogram.resize(k + 1, 0);
    ++m.influence_histogram[k];
    m.max_influences = std::max(m.max_influences, k);
    total += k;
  }
  m.mean_influences = g.vertex_count() ? double(total) / g.vertex_count() : 0.0;
  m.joints.resize(g.joints.size());
  std::vector<int> skin_index(sk.size(), -1);
  for (size_t k = 0; k < g.joints.size(); ++k) skin_index[g.joints[k]] = static_cast<int>(k);
  for (size_t k = 0; k < g.joints.size(); ++k) {
    m.joints[k].node = g.joints[k];
    m.joints[k].label = sk.label(g.joints[k]);
    const int p = sk.parent[g.joints[k]];
    m.joints[k].parent_joint = p >= 0 ? skin_index[p] : -1;
  }
  for (size_t v = 0; v < w.size(); ++v) {
    const uint32_t i = w.representative[v];
    uint32_t best = g.influence_offset[i];
    for (uint32_t k = g.influence_offset[i]; k < g.influence_offset[i + 1]; ++k)
      if (g.influence_weight[k] > g.influence_weight[best]) best = k;
    if (g.influence_offset[i + 1] > g.influence_offset[i]) ++m.joints[g.influence_joint[best]].dominant_vertices;
  }
}

}  // namespace

AssetInspection inspect_asset(const std::string& path, const std::string& wanted) {
  AssetInspection a;
  a.file = path;
  tinygltf::Model model;
  load_gltf(path, model, &a.warnings);
  const Skeleton sk = read_skeleton(model, path);
  a.generator = model.asset.generator;
  a.extensions_used = model.extensionsUsed;
  a.extensions_required = model.extensionsRequired;
  a.nodes = model.nodes.size();
  for (const auto& n : model.nodes) {
    a.named_nodes += !n.name.empty();
    a.matrix_nodes += n.matrix.size() == 16;
    a.trs_nodes += n.matrix.size() != 16 && (!n.translation.empty() || !n.rotation.empty() || !n.scale.empty());
  }
  for (const auto& acc : model.accessors) a.sparse_accessors += acc.sparse.isSparse;
  a.skins = model.skins.size();
  a.animations = model.animations.size();
  std::vector<int> nodes = skinned_mesh_nodes(model);
  if (!wanted.empty()) {
    std::string list;
    int found = -1;
    for (int n : nodes) {
      list += (list.empty() ? "" : ", ") + sk.label(n);
      if (model.nodes[n].name == wanted || "#" + std::to_string(n) == wanted || std::to_string(n) == wanted) found = n;
    }
    if (found < 0)
      throw Error(path + ": no skinned mesh node is named '" + wanted + "'" +
                  (list.empty() ? " (the asset has no skinned mesh)" : "; candidates: " + list));
    nodes = {found};
  } else if (nodes.empty()) {
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (model.nodes[i].mesh >= 0) nodes.push_back(static_cast<int>(i));
  }
  for (int n : nodes) {
    InspectedMesh m;
    inspect_mesh(model, sk, n, path, m, a.warnings);
    a.meshes.push_back(std::move(m));
  }
  return a;
}

nlohmann::ordered_json inspection_json(const AssetInspection& a) {
  using oj = nlohmann::ordered_json;
  oj j;
  j["file"] = a.file;
  j["generator"] = a.generator;
  j["extensionsUsed"] = a.extensions_used;
  j["extensionsRequired"] = a.extensions_required;
  j["nodes"] = {{"count", a.nodes}, {"named", a.named_nodes}, {"matrix", a.matrix_nodes}, {"trs", a.trs_nodes}};
  j["sparse_accessors"] = a.sparse_accessors;
  j["skins"] = a.skins;
  j["animations"] = a.animations;
  j["meshes"] = oj::array();
  for (const auto& m : a.meshes) {
    oj o;
    o["node"] = m.node;
    o["label"] = m.label;
    o["mesh"] = m.mesh;
    o["mesh_name"] = m.mesh_name;
    o["skin"] = m.skin;
    o["root_node"] = m.root;
    o["primitives"] = m.primitives;
    o["draco_primitives"] = m.draco_primitives;
    o["non_indexed_primitives"] = m.non_indexed_primitives;
    o["attributes"] = m.attributes;
    o["quantized_attributes"] = m.quantized_attributes;
    o["morph_targets"] = m.morph_targets;
    o["morph_weights"] = m.morph_weights;
    if (!m.error.empty()) {
      o["error"] = m.error;
      j["meshes"].push_back(o);
      continue;
    }
    o["vertices"] = m.vertices;
    o["welded_vertices"] = m.welded_vertices;
    o["weld_tolerance"] = m.weld_tolerance;
    o["rest_bounds"] = {{"min", m.rest_min}, {"max", m.rest_max}};
    o["triangles"] = m.triangles;
    o["welded_triangles"] = m.welded_triangles;
    o["collapsed_triangles"] = m.collapsed_triangles;
    if (m.skin >= 0) {
      o["joint_sets"] = m.joint_sets;
      o["max_influences"] = m.max_influences;
      o["mean_influences"] = m.mean_influences;
      o["influence_histogram"] = m.influence_histogram;
      o["renormalized_vertices"] = m.renormalized_vertices;
      oj js = oj::array();
      for (const auto& jt : m.joints)
        js.push_back(
            {{"node", jt.node}, {"label", jt.label}, {"parent_joint", jt.parent_joint}, {"dominant_vertices", jt.dominant_vertices}});
      o["joints"] = js;
    }
    j["meshes"].push_back(o);
  }
  j["warnings"] = a.warnings;
  return j;
}

std::string inspection_to_json(const AssetInspection& a) { return inspection_json(a).dump(2); }

}  // namespace tsk
