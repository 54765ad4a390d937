#include "synth/rig_samples.h"

#include <tiny_gltf.h>
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "fit/example_set.h"
#include "io/gltf_load.h"
#include "mesh/normals.h"
#include "mesh/weld.h"
#include "synth/angles.h"
#include "synth/dual_quaternion_skinning.h"
#include "synth/limb_samples.h"
#include "synth/muscle_model.h"
#include "synth/sample_files.h"
#include "util/gltf_builder.h"

namespace tsk::synth {

namespace fs = std::filesystem;

namespace {
// The arm sample's upper arm: the muscle model's parameters are in metres for this bone length, so
// they are used in a frame scaled by bone_length / kArmBone.
constexpr double kArmBone = 0.33;

Vec3 origin(const Mat4& m) { return m.block<3, 1>(0, 3); }

// The skinned mesh node: by name, else by index; the only one when `wanted` is empty.
int choose_mesh_node(const tinygltf::Model& model, const std::string& file, const std::string& wanted) {
  const std::vector<int> skinned = skinned_mesh_nodes(model);
  std::string list;
  for (int n : skinned)
    list += (list.empty() ? "" : ", ") + (model.nodes[n].name.empty() ? "#" + std::to_string(n) : "'" + model.nodes[n].name + "'");
  if (skinned.empty()) throw Error(file + ": has no node with both a mesh and a skin; synth --from needs a skinned mesh");
  if (wanted.empty()) {
    if (skinned.size() > 1) throw Error(file + ": has several skinned mesh nodes (" + list + "); choose one with --mesh");
    return skinned[0];
  }
  for (int n : skinned)
    if (model.nodes[n].name == wanted) return n;
  std::string key = wanted[0] == '#' ? wanted.substr(1) : wanted;
  if (!key.empty() && key.size() < 10 && key.find_first_not_of("0123456789") == std::string::npos) {
    const int idx = std::stoi(key);
    if (std::find(skinned.begin(), skinned.end(), idx) != skinned.end()) return idx;
  }
  throw Error(file + ": --mesh '" + wanted + "' is not a skinned mesh node; candidates: " + list);
}

bool in_subtree(const Skeleton& sk, int node, int root) {
  for (int v = node; v >= 0; v = sk.parent[v])
    if (v == root) return true;
  return false;
}

struct JointChoice {
  int joint = -1, parent = -1;
  std::string reason;
};

// A mid-chain joint with a large skinned region: the smaller of the parent bone's region and the
// region that J moves, preferring limb-like chains (the parent has one child joint, J has a child).
JointChoice choose_joint(const Skeleton& sk, const MeshGeometry& g, const std::vector<size_t>& dominant, const std::vector<Mat4>& world,
                         double diag, const std::string& file) {
  std::vector<int> skin_index(sk.size(), -1);
  for (size_t k = 0; k < g.joints.size(); ++k) skin_index[g.joints[k]] = static_cast<int>(k);
  std::vector<int> child_joints(sk.size(), 0);
  for (int n : g.joints)
    if (sk.parent[n] >= 0 && skin_index[sk.parent[n]] >= 0) ++child_joints[sk.parent[n]];
  JointChoice best;
  double best_score = 0;
  for (size_t k = 0; k < g.joints.size(); ++k) {
    const int j = g.joints[k], p = sk.parent[j];
    if (p < 0 || skin_index[p] < 0) continue;
    if ((origin(world[j]) - origin(world[p])).norm() < 1e-3 * diag) continue;  // no bone to lie on
    const size_t np = dominant[skin_index[p]];
    size_t nsub = 0;
    for (size_t m = 0; m < g.joints.size(); ++m)
      if (in_subtree(sk, g.joints[m], j)) nsub += dominant[m];
    double score = double(std::min(np, nsub));
    if (child_joints[p] != 1) score *= 0.25;
    if (child_joints[j] == 0) score *= 0.5;
    if (score > best_score) {
      best_score = score;
      best.joint = j;
      best.parent = p;
      best.reason = std::to_string(np) + " vertices mainly on the parent bone " + sk.label(p) + ", " + std::to_string(nsub) + " moved by " +
                    sk.label(j) + (child_joints[j] ? "" : " (an end joint: the rig has no mid-chain joint with skin on both sides)");
    }
  }
  if (best.joint < 0) throw Error(file + ": no skin joint has a parent joint with skinned vertices on both sides; choose one with --joint");
  return best;
}

struct SideChoice {
  Vec3 side;
  std::string reason;
};

// The muscle side: the way the rest pose already bends at J (flexion continues the bend), else the
// character's front (+Z, glTF's forward), else down, else +X — whichever is well away from the bone.
SideChoice choose_side(const Skeleton& sk, const MeshGeometry& g, const std::vector<size_t>& dominant, const std::vector<Mat4>& world,
                       int j, const Vec3& bone) {
  int child = -1;
  size_t child_count = 0;
  for (size_t k = 0; k < g.joints.size(); ++k) {
    const int c = g.joints[k];
    if (sk.parent[c] != j) continue;
    size_t n = 0;
    for (size_t m = 0; m < g.joints.size(); ++m)
      if (in_subtree(sk, g.joints[m], c)) n += dominant[m];
    if (child < 0 || n > child_count) {
      child = c;
      child_count = n;
    }
  }
  if (child >= 0) {
    const Vec3 d = origin(world[child]) - origin(world[j]);
    if (d.norm() > 0) {
      const Vec3 dn = d.normalized();
      const Vec3 perp = dn - dn.dot(bone) * bone;
      if (perp.norm() > std::sin(15.0 * kDeg))
        return {perp.normalized(), "the rest pose bends there (towards the child " + sk.label(child) + ")"};
    }
  }
  const std::pair<Vec3, const char*> prefs[] = {{Vec3::UnitZ(), "the front (+Z)"}, {-Vec3::UnitY(), "down (-Y)"}, {Vec3::UnitX(), "+X"}};
  for (const auto& [v, why] : prefs) {
    const Vec3 perp = v - v.dot(bone) * bone;
    if (perp.norm() > 0.5) return {perp.normalized(), std::string(why) + ", perpendicular to the bone"};
  }
  return {Vec3::UnitZ(), "+Z"};  // unreachable: one of three axes is always > 60° from the bone
}

// The rig's node hierarchy for an example: names, children, transforms (J's replaced), no meshes but
// an unskinned mesh 0 on the mesh node.
ojson example_document(const tinygltf::Model& rig, const Skeleton& sk, int mesh_node, int joint, const Mat4& joint_local,
                       const Quat& joint_rotation, const ojson& extras) {
  ojson doc;
  doc["asset"] = {{"generator", "torqueskin synth --from"}, {"version", "2.0"}, {"extras", extras}};
  ojson roots = ojson::array();
  for (size_t i = 0; i < sk.size(); ++i)
    if (sk.parent[i] < 0) roots.push_back(i);
  doc["scene"] = 0;
  doc["scenes"] = ojson::array({ojson{{"nodes", roots}}});
  ojson nodes = ojson::array();
  for (size_t i = 0; i < rig.nodes.size(); ++i) {
    const auto& n = rig.nodes[i];
    ojson o = ojson::object();
    if (!n.name.empty()) o["name"] = n.name;
    if (static_cast<int>(i) == mesh_node) o["mesh"] = 0;
    if (!n.children.empty()) o["children"] = n.children;
    if (n.matrix.size() == 16) {
      if (static_cast<int>(i) == joint) {
        ojson m = ojson::array();
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m.push_back(joint_local(r, c) + 0.0);
        o["matrix"] = m;
      } else {
        o["matrix"] = n.matrix;
      }
    } else {
      if (n.translation.size() == 3) o["translation"] = n.translation;
      if (static_cast<int>(i) == joint) {
        Quat q = joint_rotation;
        if (q.w() < 0) q.coeffs() *= -1.0;
        o["rotation"] = ojson::array({q.x() + 0.0, q.y() + 0.0, q.z() + 0.0, q.w() + 0.0});
      } else if (n.rotation.size() == 4) {
        o["rotation"] = n.rotation;
      }
      if (n.scale.size() == 3) o["scale"] = n.scale;
    }
    nodes.push_back(o);
  }
  doc["nodes"] = nodes;
  doc["meshes"] = ojson::array();
  return doc;
}

// The rig as synth reads it: its document, skeleton, mesh and welded rest shape in world space.
struct RigScene {
  tinygltf::Model rig;
  Skeleton sk;
  MeshGeometry g;
  WeldedMesh weld;
  std::vector<Mat4> rest_world;
  std::vector<Vec3> rest;         // per glTF vertex, skinned at rest
  std::vector<Vec3> rest_welded;  // per welded vertex
  double diag = 0;                // the rest shape's bounding-box diagonal
};

// Loads the rig and poses its mesh at rest: the skinned rest shape, welded, and its size.
// Examples are made to be fitted: a rig fit would refuse (no triangle with an area at rest, a
// singular inverse-bind matrix) is refused here, before any file is written. Fit's area rule.
void refuse_unfittable_rig(const RigScene& scene, const std::string& file, const std::string& mesh_label) {
  refuse_singular_inverse_binds(scene.g, scene.sk, file);
  const double min_area2 = 1e-14 * scene.diag * scene.diag;
  for (const Triangle& t : scene.weld.triangles) {
    const Vec3& a = scene.rest_welded[t[0]];
    if ((scene.rest_welded[t[1]] - a).cross(scene.rest_welded[t[2]] - a).norm() > min_area2) return;
  }
  throw Error(file + ": mesh node " + mesh_label + " has no triangle with a non-zero area at the rest pose (" +
              std::to_string(scene.g.triangles.size()) + " triangles, all degenerate or collapsed), so fit cannot use this rig");
}

RigScene load_rig_scene(const std::string& file, const RigSynthOptions& o, RigSynthResult& r) {
  RigScene scene;
  tinygltf::Model& rig = scene.rig;
  load_gltf(file, rig, &r.warnings);
  scene.sk = read_skeleton(rig, file);
  const Skeleton& sk = scene.sk;
  r.mesh_node = choose_mesh_node(rig, file, o.mesh);
  r.mesh_label = sk.label(r.mesh_node);
  scene.g = read_mesh_geometry(rig, r.mesh_node, file);
  const MeshGeometry& g = scene.g;
  if (g.renormalized_vertices)
    r.warnings.push_back(file + ": " + std::to_string(g.renormalized_vertices) +
                         " vertices had skin weights not summing to 1; renormalized");
  scene.weld = weld_vertices(g.positions, g.triangles);
  const WeldedMesh& weld = scene.weld;
  std::vector<Mat4> jm;
  compute_world(sk, sk.rest_local, scene.rest_world);
  joint_matrices(g, scene.rest_world, jm);
  scene.rest.resize(g.vertex_count());
  linear_blend_skin(g, jm.data(), g.positions.data(), nullptr, g.vertex_count(), scene.rest.data());
  scene.rest_welded.resize(weld.size());
  for (size_t v = 0; v < weld.size(); ++v) scene.rest_welded[v] = scene.rest[weld.representative[v]];
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : scene.rest_welded) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  scene.diag = (hi - lo).norm();
  refuse_unfittable_rig(scene, file, r.mesh_label);
  return scene;
}

// Per skin joint: the welded vertices whose largest weight is on it.
std::vector<size_t> dominant_vertex_counts(const MeshGeometry& g, const WeldedMesh& weld) {
  std::vector<size_t> dominant(g.joints.size(), 0);
  for (size_t v = 0; v < weld.size(); ++v) {
    const uint32_t i = weld.representative[v];
    uint32_t best = g.influence_offset[i];
    for (uint32_t k = g.influence_offset[i]; k < g.influence_offset[i + 1]; ++k)
      if (g.influence_weight[k] > g.influence_weight[best]) best = k;
    ++dominant[g.influence_joint[best]];
  }
  return dominant;
}

// The torque joint J and its parent P: chosen, or --joint checked (a skin joint with a parent); J's name
// must match it alone in the examples.
JointChoice resolve_joint(const RigScene& scene, const std::vector<size_t>& dominant, const std::string& file, const RigSynthOptions& o,
                          RigSynthResult& r) {
  const Skeleton& sk = scene.sk;
  const MeshGeometry& g = scene.g;
  JointChoice choice;
  if (o.joint.empty()) {
    choice = choose_joint(sk, g, dominant, scene.rest_world, scene.diag, file);
    r.joint_chosen = true;
    r.choice_reason = choice.reason;
  } else {
    choice.joint = sk.find(o.joint, true);
    if (choice.joint < 0) throw Error(file + ": --joint '" + o.joint + "': no node has this name or index");
    if (std::find(g.joints.begin(), g.joints.end(), choice.joint) == g.joints.end())
      throw Error(file + ": --joint " + sk.label(choice.joint) + " is not a joint of the skin of mesh node " + r.mesh_label);
    choice.parent = sk.parent[choice.joint];
    if (choice.parent < 0)
      throw Error(file + ": --joint " + sk.label(choice.joint) + " has no parent bone for the muscle to lie on; choose a child joint");
  }
  const int J = choice.joint, P = choice.parent;
  r.joint_node = J;
  r.parent_node = P;
  r.joint_label = sk.label(J);
  r.parent_label = sk.label(P);
  bool any_named = false;
  for (const auto& n : sk.name) any_named |= !n.empty();
  if (any_named && sk.name[J].empty())
    throw Error(file + ": joint " + sk.label(J) +
                " has no name but other nodes do, so its pose could not be matched in the examples; name it");
  if (any_named && sk.find(sk.name[J], false) != J)
    throw Error(file + ": joint name '" + sk.name[J] + "' is used by several nodes; example poses are matched by name, so make it unique");
  return choice;
}

// Where the parent's bone starts: P's origin, or for a joint placed on its parent (SimpleSkin) the
// middle of the skin P carries most.
Vec3 parent_bone_start(const RigScene& scene, int J, int P) {
  const MeshGeometry& g = scene.g;
  const WeldedMesh& weld = scene.weld;
  Vec3 cP = origin(scene.rest_world[P]);
  const Vec3 cJ = origin(scene.rest_world[J]);
  if ((cJ - cP).norm() <= 1e-6 * scene.diag) {
    // A joint placed on its parent (SimpleSkin): the parent's bone runs from the middle of the skin it
    // carries most to the joint.
    Vec3 sum = Vec3::Zero();
    size_t n = 0;
    for (size_t v = 0; v < weld.size(); ++v) {
      const uint32_t i = weld.representative[v];
      double best_w = 0.0;
      int best_j = -1;
      for (uint32_t k = g.influence_offset[i]; k < g.influence_offset[i + 1]; ++k)
        if (g.influence_weight[k] > best_w) {
          best_w = g.influence_weight[k];
          best_j = g.joints[g.influence_joint[k]];
        }
      if (best_j == P) {
        sum += scene.rest_welded[v];
        ++n;
      }
    }
    if (n) cP = sum / static_cast<double>(n);
  }
  return cP;
}

// The muscle on the chosen bone: the arm's biceps in a frame where this bone is the arm's upper arm, and
// per welded vertex where it sits (axial u, direction ψ, the share of it on P and J).
struct MuscleLayout {
  MuscleParams muscle;
  Vec3 cP, bone;
  double scale = 1;
  std::vector<Vec3> normal;
  std::vector<double> u, psi, share;
  BellyState belly_rest;
  double foot_center = 0, foot_length = 1;
  // The footprint's axial coordinate mapped to the biceps' own.
  double model_u(double uu) const { return muscle.belly_center + (uu - foot_center) * (muscle.belly_length / foot_length); }
};

// The bone's direction, the muscle side and the flexion axis (into `r`); the bone from cP to J.
Vec3 bone_and_side(const RigScene& scene, const std::vector<size_t>& dominant, int J, const Vec3& cP, const std::string& file,
                   const RigSynthOptions& o, RigSynthResult& r) {
  const Vec3 cJ = origin(scene.rest_world[J]);
  r.bone_length = (cJ - cP).norm();
  if (!(r.bone_length > 1e-6 * scene.diag))
    throw Error(file + ": joint " + r.joint_label + " sits on its parent " + r.parent_label +
                " (no bone to lie on); choose another --joint");
  Vec3 bone = (cJ - cP) / r.bone_length;
  const SideChoice side = choose_side(scene.sk, scene.g, dominant, scene.rest_world, J, bone);
  r.side = side.side;
  r.side_reason = side.reason;
  r.axis = bone.cross(side.side).normalized();  // R(axis, +φ) turns the bone direction towards `side`
  r.flex_max_deg = o.max_angle_deg > 0 ? o.max_angle_deg : 90.0;
  return bone;
}

// The muscle: the arm's biceps, in a frame where this bone is the arm's upper arm; ψ = 0 on `side`.
MuscleLayout lay_out_muscle(const RigScene& scene, int J, int P, const Vec3& cP, const Vec3& bone, const RigSynthResult& r) {
  const MeshGeometry& g = scene.g;
  const WeldedMesh& weld = scene.weld;
  MuscleLayout m;
  m.cP = cP;
  m.bone = bone;
  MuscleParams& muscle = m.muscle;
  muscle = limb_def(Limb::Arm).muscle;
  muscle.side_angle = 0.0;
  if (r.flex_max_deg * kDeg > 2.0 * muscle.phi_peak)
    throw Error("synth: --max-angle must be at most " + std::to_string(2.0 * muscle.phi_peak / kDeg) + " degrees");
  m.scale = r.bone_length / kArmBone;
  const Vec3 e2 = bone.cross(r.side);
  m.normal.resize(weld.size());
  vertex_normals(scene.rest_welded.data(), weld.size(), weld.triangles, m.normal.data());
  // Where the muscle sits on each welded vertex: axial u and direction ψ in the scaled frame, and how
  // much of the vertex belongs to the bones it spans (weights on P and J), so nearby body parts on
  // other bones stay put.
  int p_index = -1, j_index = -1;
  for (size_t k = 0; k < g.joints.size(); ++k) {
    if (g.joints[k] == P) p_index = static_cast<int>(k);
    if (g.joints[k] == J) j_index = static_cast<int>(k);
  }
  m.u.resize(weld.size());
  m.psi.resize(weld.size());
  m.share.assign(weld.size(), 0.0);
  for (size_t v = 0; v < weld.size(); ++v) {
    const Vec3 d = scene.rest_welded[v] - cP;
    m.u[v] = d.dot(bone) / m.scale;
    const Vec3 radial = d - d.dot(bone) * bone;
    m.psi[v] = std::atan2(radial.dot(e2), radial.dot(r.side));
    const uint32_t i = weld.representative[v];
    for (uint32_t k = g.influence_offset[i]; k < g.influence_offset[i + 1]; ++k)
      if (static_cast<int>(g.influence_joint[k]) == p_index || static_cast<int>(g.influence_joint[k]) == j_index)
        m.share[v] += g.influence_weight[k];
  }
  m.belly_rest = belly_state(muscle, 0.0, 0.0);
  m.foot_center = muscle.belly_center;
  m.foot_length = muscle.belly_length;
  return m;
}

// The belly's footprint on the skin (axial centre and length in the scaled frame). Coarse meshes
// (RiggedSimple has rings only at the joints) may have no vertex over the biceps' footprint; then
// the footprint is stretched from a quarter of the bone to past the joint, the belly itself unchanged.
void fit_footprint(const RigScene& scene, MuscleLayout& m, const std::string& file, RigSynthResult& r) {
  const WeldedMesh& weld = scene.weld;
  auto count_covered = [&] {
    const BellyState full = belly_state(m.muscle, r.flex_max_deg * kDeg, 1e9);
    size_t n = 0;
    for (size_t v = 0; v < weld.size(); ++v)
      if (m.share[v] > 0 && skin_offset(m.muscle, full, m.belly_rest, m.model_u(m.u[v]), m.psi[v]) > 0) ++n;
    return n;
  };
  size_t on_bones = 0;
  for (size_t v = 0; v < weld.size(); ++v) on_bones += m.share[v] >= 0.5;
  r.muscle_vertices = count_covered();
  if (r.muscle_vertices < std::max<size_t>(8, on_bones / 20)) {
    m.foot_center = 0.75 * kArmBone;
    m.foot_length = 1.0 * kArmBone;
    r.footprint_stretched = true;
    r.muscle_vertices = count_covered();
  }
  if (r.muscle_vertices == 0)
    r.warnings.push_back(file + ": no vertex lies over the muscle on bone " + r.parent_label + " -> " + r.joint_label +
                         "; the examples differ from the rig only by dual-quaternion skinning");
}

// Ground truth at (φ, τ): J turned about its origin, the muscle's skin offset along the rest normals,
// dual-quaternion skinned; world space per glTF vertex.
struct GroundTruth {
  const RigScene& scene;
  const MuscleLayout& m;
  int J;
  Vec3 axis_local;  // the flexion axis in P's frame
  Quat q_rest;      // J's rest rotation
  RigSynthResult& r;
  std::vector<DualQuat> dq;
  std::vector<DualQuat> q;
  std::vector<double> w;

  GroundTruth(const RigScene& scene_, const MuscleLayout& m_, int J_, int P, RigSynthResult& r_)
      : scene(scene_), m(m_), J(J_), r(r_), dq(scene_.g.joints.size()) {
    // J's local transform at flexion φ: the world rotation about J's origin, expressed in P's frame.
    const Mat3 RP = rotation_part(scene.rest_world[P]);
    axis_local = (RP.transpose() * r.axis).normalized();
    const auto& jn = scene.rig.nodes[J];
    q_rest = jn.rotation.size() == 4 ? Quat(jn.rotation[3], jn.rotation[0], jn.rotation[1], jn.rotation[2]).normalized() : Quat::Identity();
  }

  // `jl` / `q_new` receive J's local transform, `world` the posed nodes' world transforms.
  std::vector<Vec3> operator()(double phi, double torque, Mat4& jl, Quat& q_new, std::vector<Mat4>& world) {
    const Skeleton& sk = scene.sk;
    const MeshGeometry& g = scene.g;
    const WeldedMesh& weld = scene.weld;
    const std::vector<Mat4>& rest_world = scene.rest_world;
    const Quat turn(Eigen::AngleAxisd(phi, axis_local));
    std::vector<Mat4> local = sk.rest_local;
    jl = local[J];
    jl.block<3, 3>(0, 0) = turn.toRotationMatrix() * jl.block<3, 3>(0, 0);  // translation unchanged: J turns about its origin
    local[J] = jl;
    q_new = (turn * q_rest).normalized();
    compute_world(sk, local, world);
    for (size_t k = 0; k < g.joints.size(); ++k) {
      const int n = g.joints[k];
      if (!in_subtree(sk, n, J)) {
        dq[k] = DualQuat();
        continue;
      }
      // Rigid rest → pose motion of the joint (rotation parts, so any scale in the rig drops out).
      Mat4 mm = Mat4::Identity();
      const Mat3 rr = rotation_part(world[n]) * rotation_part(rest_world[n]).transpose();
      mm.block<3, 3>(0, 0) = rr;
      mm.block<3, 1>(0, 3) = origin(world[n]) - rr * origin(rest_world[n]);
      dq[k] = dual_quat_from_rigid(mm);
    }
    const BellyState now = belly_state(m.muscle, phi, torque);
    std::vector<double> offset(weld.size(), 0.0);
    for (size_t v = 0; v < weld.size(); ++v)
      if (m.share[v] > 0) offset[v] = m.share[v] * m.scale * skin_offset(m.muscle, now, m.belly_rest, m.model_u(m.u[v]), m.psi[v]);
    std::vector<Vec3> y(g.vertex_count());
    for (size_t i = 0; i < g.vertex_count(); ++i) {
      const uint32_t v = weld.weld_map[i];
      r.max_offset = std::max(r.max_offset, offset[v]);
      const Vec3 x = scene.rest[i] + offset[v] * m.normal[v];
      q.clear();
      w.clear();
      for (uint32_t k = g.influence_offset[i]; k < g.influence_offset[i + 1]; ++k) {
        q.push_back(dq[g.influence_joint[k]]);
        w.push_back(g.influence_weight[k]);
      }
      y[i] = dual_quat_blend_apply(q.data(), w.data(), static_cast<int>(q.size()), x);
    }
    return y;
  }
};

// Welded triangles that fold over at flexion φ (full torque): their normal points away from both the
// parent's (unmoved) and the child's (turned) rest normal, or they collapse — the skin has passed
// through itself. Returns their count; `fraction` their share of the rest area over P and J.
size_t folded_triangles(const RigScene& scene, const MuscleLayout& m, GroundTruth& ground_truth, const Vec3& axis, double phi,
                        double& fraction) {
  const WeldedMesh& weld = scene.weld;
  const std::vector<Vec3>& rest_welded = scene.rest_welded;
  Mat4 jl;
  Quat qn;
  std::vector<Mat4> world;
  const std::vector<Vec3> y = ground_truth(phi, 40.0, jl, qn, world);
  const Mat3 turn = Eigen::AngleAxisd(phi, axis).toRotationMatrix();
  size_t n = 0;
  double folded_area = 0, region_area = 0;
  for (const Triangle& t : weld.triangles) {
    const Vec3 n0 = (rest_welded[t[1]] - rest_welded[t[0]]).cross(rest_welded[t[2]] - rest_welded[t[0]]);
    if (!(n0.norm() > 0)) continue;
    if (m.share[t[0]] > 0 || m.share[t[1]] > 0 || m.share[t[2]] > 0) region_area += n0.norm();
    const Vec3 &a = y[weld.representative[t[0]]], &b = y[weld.representative[t[1]]], &c = y[weld.representative[t[2]]];
    const Vec3 n1 = (b - a).cross(c - a);
    if ((n1.dot(n0) < 0 && n1.dot(turn * n0) < 0) || n1.norm() < 1e-3 * n0.norm()) {
      ++n;
      folded_area += n0.norm();
    }
  }
  fraction = region_area > 0 ? folded_area / region_area : 0.0;
  return n;
}

// The flexion range: --max-angle as given, else shrunk in 15° steps (to 30° at least) while more than
// 1% of the skin over the two bones folds over; warns where the final range still folds.
void choose_flexion_range(const RigScene& scene, const MuscleLayout& m, GroundTruth& ground_truth, const std::string& file,
                          const RigSynthOptions& o, RigSynthResult& r) {
  double fraction = 0;
  if (o.max_angle_deg > 0) {
    r.folded_triangles = folded_triangles(scene, m, ground_truth, r.axis, r.flex_max_deg * kDeg, fraction);
  } else {
    // The default range shrinks in 15° steps (to 30° at least) while more than 1% of the skin over the
    // two bones folds over.
    for (;;) {
      r.folded_triangles = folded_triangles(scene, m, ground_truth, r.axis, r.flex_max_deg * kDeg, fraction);
      if (fraction <= 0.01 || r.flex_max_deg <= 30.0) break;
      r.flex_max_deg -= 15.0;
      r.range_reduced = true;
    }
  }
  if (fraction > 0.01)
    r.warnings.push_back(
        file + ": at " + std::to_string(int(std::lround(r.flex_max_deg))) + " degrees of flexion " + std::to_string(r.folded_triangles) +
        " triangles fold over (self-intersection); the examples may be hard to fit: try a smaller --max-angle or another --joint");
}

// One example file: the ground truth at its (φ, τ) in the mesh node's frame, on the rig's hierarchy.
void write_example(const fs::path& root, const ExampleSpec& e, const RigScene& scene, GroundTruth& ground_truth,
                   const std::vector<uint32_t>& indices, int J, const RigSynthResult& r) {
  const MeshGeometry& g = scene.g;
  Mat4 jl;
  Quat q_new;
  std::vector<Mat4> world;
  const std::vector<Vec3> y = ground_truth(e.flexion_deg * kDeg, e.torque, jl, q_new, world);
  const Mat4 mesh_world_inv = world[r.mesh_node].inverse();
  std::vector<float> pos;
  pos.reserve(3 * g.vertex_count());
  for (const Vec3& p : y) {
    const Vec3 s = mesh_world_inv.block<3, 3>(0, 0) * p + mesh_world_inv.block<3, 1>(0, 3);
    pos.insert(pos.end(), {float(s.x()), float(s.y()), float(s.z())});
  }
  const ojson extras = {{"torque_joint", J}, {"flexion_deg", json_number(e.flexion_deg)}, {"torque", json_number(e.torque)}};
  ojson doc = example_document(scene.rig, scene.sk, r.mesh_node, J, jl, q_new, extras);
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin);
  const int pa = b.add_floats(pos, "VEC3", 34962, true);
  int ia;
  if (g.vertex_count() < 65536)
    ia = b.add_uint16(std::vector<uint16_t>(indices.begin(), indices.end()), "SCALAR", 34963);
  else
    ia = b.add_uint32(indices, "SCALAR", 34963);
  b.finish();
  doc["meshes"].push_back({{"primitives", ojson::array({ojson{{"attributes", {{"POSITION", pa}}}, {"indices", ia}, {"mode", 4}}})}});
  write_glb_atomic((root / e.file).string(), doc, bin);
}

// The manifests name the rig where it is: relative to DIR; examples of an earlier plan are removed.
void write_manifests(const fs::path& root, const RigScene& scene, const std::string& file, int J, const LimbDef& plan_def,
                     const SamplePlan& plan, RigSynthResult& r) {
  std::error_code ec;
  const fs::path rig_abs = fs::absolute(file, ec).lexically_normal();
  const fs::path dir_abs = fs::absolute(root, ec).lexically_normal();
  r.rig_reference = rig_abs.lexically_relative(dir_abs).generic_string();
  if (r.rig_reference.empty()) r.rig_reference = rig_abs.generic_string();
  const std::string mesh_name = scene.rig.nodes[r.mesh_node].name;
  if (mesh_name.empty() && skinned_mesh_nodes(scene.rig).size() > 1)
    throw Error(file + ": mesh node " + r.mesh_label +
                " has no name, and a manifest can select one of several skinned meshes only by name; name it");
  const ojson joint = scene.sk.name[J].empty() ? ojson(J) : ojson(scene.sk.name[J]);
  write_sample_manifest((root / "manifest.json").string(), r.rig_reference, mesh_name, joint, plan_def.torque_min, plan_def.torque_max,
                        plan.examples);
  write_sample_manifest((root / "heldout.json").string(), r.rig_reference, mesh_name, joint, plan_def.torque_min, plan_def.torque_max,
                        plan.heldout);
  remove_stale_examples(root / "examples", plan.examples);
  remove_stale_examples(root / "heldout", plan.heldout);
}

}  // namespace

RigSynthResult write_rig_samples(const std::string& dir, const RigSynthOptions& o) {
  if (dir.empty()) throw Error("synth: no output folder given");
  if (o.angles < 0 || o.torques < 0 || o.max_angle_deg < 0) throw Error("synth: sizes must not be negative");
  RigSynthResult r;
  r.dir = dir;
  const std::string& file = o.rig;
  const RigScene scene = load_rig_scene(file, o, r);
  const std::vector<size_t> dominant = dominant_vertex_counts(scene.g, scene.weld);
  const JointChoice choice = resolve_joint(scene, dominant, file, o, r);
  const int J = choice.joint, P = choice.parent;
  const Vec3 cP = parent_bone_start(scene, J, P);
  const Vec3 bone = bone_and_side(scene, dominant, J, cP, file, o, r);
  MuscleLayout muscle = lay_out_muscle(scene, J, P, cP, bone, r);
  fit_footprint(scene, muscle, file, r);

  std::vector<uint32_t> indices;
  indices.reserve(scene.g.triangles.size() * 3);
  for (const Triangle& t : scene.g.triangles) indices.insert(indices.end(), t.begin(), t.end());
  GroundTruth ground_truth(scene, muscle, J, P, r);
  choose_flexion_range(scene, muscle, ground_truth, file, o, r);
  r.max_offset = 0;
  LimbDef plan_def;
  plan_def.flex_min_deg = 0.0;
  plan_def.flex_max_deg = r.flex_max_deg;
  plan_def.torque_min = 0.0;
  plan_def.torque_max = 40.0;  // the arm's range: the muscle's activation saturates near it
  const SamplePlan plan = plan_samples(plan_def, o.angles ? o.angles : 6, o.torques ? o.torques : 5);

  const fs::path root(dir);
  make_sample_dir(root / "examples");
  make_sample_dir(root / "heldout");
  for (const auto* specs : {&plan.examples, &plan.heldout})
    for (const ExampleSpec& e : *specs) write_example(root, e, scene, ground_truth, indices, J, r);
  write_manifests(root, scene, file, J, plan_def, plan, r);

  r.vertices = static_cast<int>(scene.g.vertex_count());
  r.welded = static_cast<int>(scene.weld.size());
  r.triangles = static_cast<int>(scene.weld.triangles.size());
  r.examples = static_cast<int>(plan.examples.size());
  r.heldout = static_cast<int>(plan.heldout.size());
  return r;
}

}  // namespace tsk::synth
