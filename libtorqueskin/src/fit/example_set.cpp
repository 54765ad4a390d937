#include "fit/example_set.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include <Eigen/QR>

#include "io/gltf_load.h"
#include "model/blend_polynomial.h"
#include "skeleton/pose.h"

namespace tsk {

double ExampleSet::tau_hat(size_t i) const { return normalized_torque(examples[i].torque, torque_min, torque_max); }

double ExampleSet::tau_hat(size_t i, size_t k) const { return normalized_torque(examples[i].torques[k], channels[k].min, channels[k].max); }

double ExampleSet::limb_length() const {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& p : rest) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return rest.empty() ? 1.0 : (hi - lo).norm();
}

void skin_welded(const ExampleSet& set, const std::vector<Mat4>& local, std::vector<Vec3>& out) {
  std::vector<Mat4> world, jm;
  compute_world(set.skeleton, local, world);
  joint_matrices(set.rig, world, jm);
  out.resize(set.weld.size());
  linear_blend_skin(set.rig, jm.data(), set.bind.data(), set.weld.representative.data(), set.weld.size(), out.data());
}

void refuse_singular_inverse_binds(const MeshGeometry& rig, const Skeleton& skeleton, const std::string& file) {
  for (size_t j = 0; j < rig.inverse_bind.size(); ++j)
    if (!(std::abs(rig.inverse_bind[j].block<3, 3>(0, 0).determinant()) > 0.0))
      throw Error(file + ": /skins/" + std::to_string(rig.skin) + "/inverseBindMatrices: matrix " + std::to_string(j) + " (joint " +
                  skeleton.label(rig.joints[j]) + ") is singular, so fit cannot use this rig; fix the skin's inverse bind matrices");
}

namespace {

// An example's mesh matches the rig's vertex for vertex: the same count and the same split into
// primitives (same total, split differently: vertex v is not the rig's v). fit, eval and
// preview --error-against refuse the same examples with the same message.
void check_example_mesh(const MeshGeometry& g, const MeshGeometry& rig, const std::string& file, const std::string& mesh_name) {
  if (g.vertex_count() != rig.vertex_count())
    throw Error(file + ": mesh node '" + mesh_name + "' has " + std::to_string(g.vertex_count()) + " vertices, the rig's has " +
                std::to_string(rig.vertex_count()) + "; examples must keep the rig's primitives and vertex order");
  if (g.primitive_offset != rig.primitive_offset)
    throw Error(file + ": mesh node '" + mesh_name + "' has " + std::to_string(g.primitive_offset.size() - 1) +
                " primitives split at other vertices than the rig's " + std::to_string(rig.primitive_offset.size() - 1) +
                "; examples must keep the rig's primitives and vertex order (export them from the rig's mesh)");
}

int find_mesh_node(const tinygltf::Model& model, const std::string& file, const std::string& wanted) {
  const std::vector<int> skinned = skinned_mesh_nodes(model);
  if (!wanted.empty()) {
    for (int n : skinned)
      if (model.nodes[n].name == wanted) return n;
    std::string list;
    for (int n : skinned)
      list += (list.empty() ? "" : ", ") + (model.nodes[n].name.empty() ? "#" + std::to_string(n) : "'" + model.nodes[n].name + "'");
    throw Error(file + ": no skinned mesh node is named '" + wanted + "'" +
                (list.empty() ? " (the asset has no skinned mesh)" : "; candidates: " + list));
  }
  if (skinned.empty()) throw Error(file + ": the rig has no node with both a mesh and a skin; torqueskin needs a skinned mesh");
  if (skinned.size() > 1) {
    std::string list;
    for (int n : skinned)
      list += (list.empty() ? "" : ", ") + (model.nodes[n].name.empty() ? "#" + std::to_string(n) : "'" + model.nodes[n].name + "'");
    throw Error(file + ": the rig has several skinned mesh nodes (" + list + "); name one in the manifest's \"mesh\"");
  }
  return skinned[0];
}

// The manifest's channels as nodes of the rig with their ranges (the range defaults to the examples'
// own); a channel joint must be a skin joint, and each joint carries one channel.
void resolve_channels(ExampleSet& set) {
  const Manifest& m = set.manifest;
  const bool several = !m.channels.empty();
  std::vector<ManifestChannel> channels =
      several ? m.channels : std::vector<ManifestChannel>{{m.torque_joint, m.torque_min, m.torque_max, m.unit}};
  for (size_t k = 0; k < channels.size(); ++k) {
    const std::string ptr = several ? "/torques/" + std::to_string(k) : std::string("/torque");
    TorqueChannelRange c;
    c.name = channels[k].joint;
    c.unit = channels[k].unit;
    c.node = set.skeleton.find(c.name, true);
    if (c.node < 0)
      throw Error(m.path + ": " + ptr + "/joint: no node named '" + c.name + "' in the rig " + m.rig +
                  " (use a node name or a node index)");
    if (std::find(set.rig.joints.begin(), set.rig.joints.end(), c.node) == set.rig.joints.end())
      throw Error(m.path + ": " + ptr + "/joint: node " + set.skeleton.label(c.node) + " is not a joint of the mesh's skin");
    for (size_t j = 0; j < k; ++j)
      if (set.channels[j].node == c.node)
        throw Error(m.path + ": " + ptr + "/joint: '" + c.name + "' is the joint of /torques/" + std::to_string(j) + " ('" +
                    set.channels[j].name + "'); each joint carries one channel (merge them into one)");
    double lo = 1e300, hi = -1e300;
    for (const auto& e : m.examples) {
      const double tau = several ? e.torques[k] : e.torque;
      lo = std::min(lo, tau);
      hi = std::max(hi, tau);
    }
    c.min = channels[k].min.value_or(lo);
    c.max = channels[k].max.value_or(hi);
    if (!(c.min < c.max))
      throw Error(m.path + ": " + ptr + ": the torque range is empty (min " + std::to_string(c.min) + ", max " + std::to_string(c.max) +
                  "); the examples need at least two different torques" + (several ? " on channel '" + c.name + "'" : std::string()));
    set.channels.push_back(c);
  }
}

// Every channel is met at its minimum and its maximum by some example (its predictors are anchored there).
void check_channel_extremes(const ExampleSet& set) {
  const Manifest& m = set.manifest;
  for (size_t k = 0; k < set.channels.size(); ++k) {
    const TorqueChannelRange& c = set.channels[k];
    const double eps = 1e-9 * (c.max - c.min);
    bool has_min = false, has_max = false;
    for (const auto& e : set.examples) {
      has_min |= std::abs(e.torques[k] - c.min) <= eps;
      has_max |= std::abs(e.torques[k] - c.max) <= eps;
    }
    const std::string which = set.several_channels() ? " on channel '" + c.name + "'" : std::string();
    if (!has_min)
      throw Error(m.path + ": no example has the minimum torque " + std::to_string(c.min) + which + "; D_min is trained on those" +
                  (set.several_channels() ? " (add examples with that channel at its minimum)" : ""));
    if (!has_max)
      throw Error(m.path + ": no example has the maximum torque " + std::to_string(c.max) + which + "; D_max is trained on those" +
                  (set.several_channels() ? " (add examples with that channel at its maximum)" : ""));
  }
}

// Channels whose torques vary together over the examples (|correlation| ≥ 0.99, or one constant given
// the others) cannot have their effects told apart; the fit would split them arbitrarily.
void check_channels_separable(const ExampleSet& set) {
  const size_t K = set.channels.size(), n = set.examples.size();
  MatX T(n, K + 1);
  for (size_t i = 0; i < n; ++i) {
    T(i, K) = 1.0;
    for (size_t k = 0; k < K; ++k) T(i, k) = set.tau_hat(i, k);
  }
  for (size_t a = 0; a < K; ++a)
    for (size_t b = a + 1; b < K; ++b) {
      const VecX x = T.col(a).array() - T.col(a).mean(), y = T.col(b).array() - T.col(b).mean();
      const double corr = x.dot(y) / std::sqrt(x.squaredNorm() * y.squaredNorm());
      if (std::abs(corr) >= 0.99)
        throw Error(set.manifest.path + ": /examples: channels '" + set.channels[a].name + "' and '" + set.channels[b].name +
                    "' vary together in every example (correlation " + std::to_string(corr) +
                    "), so their effects cannot be separated; add examples where one is loaded and the other is not");
    }
  Eigen::ColPivHouseholderQR<MatX> qr(T);
  qr.setThreshold(1e-6);
  if (qr.rank() < static_cast<Eigen::Index>(K + 1))
    throw Error(set.manifest.path + ": /examples: one channel's torque is a combination of the others' in every example, so their " +
                "effects cannot be separated; vary the channels independently (each loaded while the others are not)");
}

// Loads a glTF the manifest refers to (by its resolved path) into `model`.
using GltfLoader = std::function<void(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings)>;

ExampleSet build_example_set(Manifest manifest, const GltfLoader& load, bool require_extremes) {
  ExampleSet set;
  set.manifest = std::move(manifest);
  const Manifest& m = set.manifest;
  tinygltf::Model rig;
  load(m.rig, rig, &set.warnings);
  set.skeleton = read_skeleton(rig, m.rig);
  const int mesh_node = find_mesh_node(rig, m.rig, m.mesh);
  set.rig = read_mesh_geometry(rig, mesh_node, m.rig);
  set.skeleton.skin_joints = set.rig.joints;  // every example must pose these
  refuse_singular_inverse_binds(set.rig, set.skeleton, m.rig);
  if (set.rig.renormalized_vertices)
    set.warnings.push_back(m.rig + ": " + std::to_string(set.rig.renormalized_vertices) +
                           " vertices had skin weights not summing to 1; renormalized");
  set.weld = weld_vertices(set.rig.positions, set.rig.triangles);
  if (set.weld.collapsed_triangles)
    set.warnings.push_back(m.rig + ": " + std::to_string(set.weld.collapsed_triangles) +
                           " triangles collapse when seam vertices are welded; ignored");
  set.bind.resize(set.weld.size());
  for (size_t v = 0; v < set.weld.size(); ++v) set.bind[v] = set.rig.positions[set.weld.representative[v]];
  skin_welded(set, set.skeleton.rest_local, set.rest);

  // Triangles with zero rest area have no deformation gradient.
  const double len = set.limb_length();
  size_t degenerate = 0;
  int first_bad = -1;
  for (size_t t = 0; t < set.weld.triangles.size(); ++t) {
    const Triangle& tri = set.weld.triangles[t];
    const double a2 = (set.rest[tri[1]] - set.rest[tri[0]]).cross(set.rest[tri[2]] - set.rest[tri[0]]).norm();
    if (!(a2 > 1e-14 * len * len)) {
      if (first_bad < 0) first_bad = static_cast<int>(set.weld.source_triangle[t]);
      ++degenerate;
      continue;
    }
    set.triangles.push_back(tri);
  }
  if (set.triangles.empty()) throw Error(m.rig + ": the skinned mesh has no triangle with a non-zero area");
  if (degenerate)
    set.warnings.push_back(m.rig + ": " + std::to_string(degenerate) +
                           " degenerate (zero-area) triangles ignored, the first is glTF triangle " + std::to_string(first_bad) +
                           " of the mesh");

  resolve_channels(set);
  set.torque_node = set.channels[0].node;
  set.torque_min = set.channels[0].min;
  set.torque_max = set.channels[0].max;

  const std::string mesh_name = rig.nodes[mesh_node].name;
  for (size_t i = 0; i < m.examples.size(); ++i) {
    const auto& me = m.examples[i];
    tinygltf::Model ex;
    load(me.file, ex, &set.warnings);
    Example e;
    e.file = me.file;
    e.torque = me.torque;
    e.torques = me.torques.empty() ? std::vector<double>{me.torque} : me.torques;
    e.local = pose_from_asset(ex, me.file, set.skeleton, &set.warnings);
    // The example's mesh node: same name as the rig's, or the node with the same index when unnamed.
    int node = -1;
    for (size_t n = 0; n < ex.nodes.size(); ++n)
      if (ex.nodes[n].mesh >= 0 && ex.nodes[n].name == mesh_name) node = static_cast<int>(n);
    if (node < 0 && mesh_name.empty() && mesh_node < static_cast<int>(ex.nodes.size()) && ex.nodes[mesh_node].mesh >= 0) node = mesh_node;
    if (node < 0)
      throw Error(me.file + ": has no mesh node named '" + mesh_name +
                  "' (each example needs the rig's mesh node, with the example shape)");
    const MeshGeometry g = read_mesh_geometry(ex, node, me.file);
    check_example_mesh(g, set.rig, me.file, mesh_name);
    const Skeleton exsk = read_skeleton(ex, me.file);
    std::vector<Mat4> exlocal(exsk.size()), exworld;
    for (size_t n = 0; n < exsk.size(); ++n) exlocal[n] = exsk.rest_local[n];
    compute_world(exsk, exlocal, exworld);
    const std::vector<Vec3> world = world_positions(g, exsk, exworld);
    e.shape.resize(set.weld.size());
    for (size_t v = 0; v < set.weld.size(); ++v) e.shape[v] = world[set.weld.representative[v]];
    skin_welded(set, e.local, e.lbs);
    set.examples.push_back(std::move(e));
  }
  if (!require_extremes) return set;
  check_channel_extremes(set);
  if (set.several_channels()) check_channels_separable(set);
  return set;
}

}  // namespace

ExampleSet load_example_set(const std::string& manifest_path, bool require_extremes) {
  return build_example_set(read_manifest(manifest_path), load_gltf, require_extremes);
}

ExampleSet load_example_set_from_memory(const std::string& manifest_text, const std::string& manifest_name, const FileReader& read_file,
                                        bool require_extremes) {
  const GltfLoader load = [&](const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings) {
    const std::string bytes = read_file(path);
    const std::function<std::string(const std::string&)> reader = read_file;
    load_gltf_from_memory(bytes, path, std::filesystem::path(path).parent_path().generic_string(), model, warnings, &reader);
  };
  return build_example_set(parse_manifest(manifest_text, manifest_name), load, require_extremes);
}

ExampleShape load_example_shape(const std::string& path, const Skeleton& rig_skeleton, const std::string& name,
                                const MeshGeometry& rig_mesh) {
  tinygltf::Model ex;
  load_gltf(path, ex, nullptr);
  int node = -1;
  for (size_t n = 0; n < ex.nodes.size(); ++n)
    if (ex.nodes[n].mesh >= 0 && ex.nodes[n].name == name) node = static_cast<int>(n);
  if (node < 0) throw Error(path + ": has no mesh node named '" + name + "' (the example must hold the rig's mesh node with its shape)");
  const MeshGeometry g = read_mesh_geometry(ex, node, path);
  check_example_mesh(g, rig_mesh, path, name);
  const Skeleton sk = read_skeleton(ex, path);
  std::vector<Mat4> world;
  compute_world(sk, sk.rest_local, world);
  ExampleShape out;
  out.positions = world_positions(g, sk, world);
  if (ex.asset.extras.Has("torque") && ex.asset.extras.Get("torque").IsNumber())
    out.torque = ex.asset.extras.Get("torque").GetNumberAsDouble();
  out.local = pose_from_asset(ex, path, rig_skeleton, &out.pose_warnings);
  return out;
}

}  // namespace tsk
