#include "synth/limb_samples.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "synth/angles.h"
#include "synth/dual_quaternion_skinning.h"
#include "synth/rigid_transform.h"
#include "synth/sample_files.h"
#include "util/gltf_builder.h"

namespace tsk::synth {

namespace fs = std::filesystem;

namespace {
constexpr int kMaxExamples = 10000;

Quat axis_angle(double deg, const Vec3& axis) { return Quat(Eigen::AngleAxisd(deg * kDeg, axis)); }

// The limb frame is the root joint's rest frame only if the chain is straight along +Y there.
void check_straight_chain(const LimbDef& d) {
  double u = 0.0;
  for (int j = 1; j < 3; ++j) {
    const Vec3& t = d.joints[j].translation;
    const Vec3 y = d.joints[j].rotation * Vec3::UnitY();
    if (std::abs(t.x()) > 0.0 || std::abs(t.z()) > 0.0 || !(t.y() > 0.0) || (y - Vec3::UnitY()).norm() > 1e-12)
      throw Error("internal: limb '" + d.limb + "': child joints must sit on the parent's +Y and twist about it");
    u += t.y();
  }
  if (!(u < d.tube.length)) throw Error("internal: limb '" + d.limb + "': the end joint lies beyond the tip");
}

// `+ 0.0` turns −0.0 (from 0 · negative sine) into 0.0, so the JSON never prints "-0.0".
ojson vec_json(const Vec3& v) { return ojson::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }

ojson quat_json(Quat q) {
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one sign per rotation, so the bytes are canonical
  return ojson::array({q.x() + 0.0, q.y() + 0.0, q.z() + 0.0, q.w() + 0.0});
}

std::vector<float> flatten(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const Vec3& p : v) out.insert(out.end(), {float(p.x()), float(p.y()), float(p.z())});
  return out;
}

std::vector<Vec3> round_to_float(const std::vector<Vec3>& v) {
  std::vector<Vec3> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = v[i].cast<float>().cast<double>();
  return out;
}

// asset, scene and the node hierarchy shared by the rig and the examples: node 0 is the mesh node (a
// root with identity transform), nodes 1..3 the joint chain.
ojson base_document(const LimbDef& d, double flexion, bool skinned, const ojson& extras, double parent_angle = 0.0, double twist = 0.0) {
  ojson doc;
  doc["asset"] = {{"generator", "torqueskin synth"}, {"version", "2.0"}};
  if (!extras.is_null()) doc["asset"]["extras"] = extras;
  doc["scene"] = 0;
  doc["scenes"] = ojson::array({ojson{{"nodes", ojson::array({0, 1})}}});
  ojson mesh_node = {{"name", d.mesh_name}, {"mesh", 0}};
  if (skinned) mesh_node["skin"] = 0;
  ojson nodes = ojson::array({mesh_node});
  for (int j = 0; j < 3; ++j) {
    ojson n = {{"name", d.joints[j].name}};
    if (j < 2) n["children"] = ojson::array({j + 2});
    n["translation"] = vec_json(d.joints[j].translation);
    const bool turned_parent = j == 0 && parent_angle != 0.0;
    const bool twisted_end = j == 2 && twist != 0.0;
    n["rotation"] = quat_json(j == 1          ? flexed_rotation(d, flexion)
                              : turned_parent ? parent_rotation(d, parent_angle)
                              : twisted_end   ? twisted_rotation(d, twist)
                                              : d.joints[j].rotation);
    nodes.push_back(n);
  }
  doc["nodes"] = nodes;
  doc["meshes"] = ojson::array();  // placeholders keep the key order; filled once accessors exist
  if (skinned) doc["skins"] = ojson::array();
  return doc;
}

int add_indices(GltfBuilder& b, const std::vector<uint32_t>& indices, size_t vertex_count) {
  if (vertex_count < 65536) {
    std::vector<uint16_t> i16(indices.begin(), indices.end());
    return b.add_uint16(i16, "SCALAR", 34963);
  }
  return b.add_uint32(indices, "SCALAR", 34963);
}

// The sample clip's torque-joint rotation keys (times, quaternions x y z w), hemisphere-continuous.
void clip_keys(const LimbDef& d, std::vector<float>& times, std::vector<float>& rotations) {
  const int keys = static_cast<int>(std::lround(d.clip_seconds * kClipKeyRate)) + 1;
  Quat previous = Quat::Identity();
  for (int k = 0; k < keys; ++k) {
    const double t = d.clip_seconds * k / (keys - 1);
    const double flexion = d.clip_peak_deg * kDeg * 0.5 * (1.0 - std::cos(2.0 * kPi * t / d.clip_seconds));
    Quat q = flexed_rotation(d, flexion);
    if (k > 0 && q.coeffs().dot(previous.coeffs()) < 0.0) q.coeffs() *= -1.0;
    previous = q;
    times.push_back(static_cast<float>(t));
    rotations.insert(rotations.end(), {float(q.x()), float(q.y()), float(q.z()), float(q.w())});
  }
}

void write_rig(const std::string& path, const LimbRig& rig) {
  const LimbDef& d = rig.def;
  const LimbMesh& m = rig.mesh;
  ojson doc = base_document(d, 0.0, true, ojson());
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin);
  const int pos = b.add_floats(flatten(rig.rest), "VEC3", 34962, true);
  const int nrm = b.add_floats(flatten(rig.rest_normals), "VEC3", 34962);
  std::vector<float> uv;
  uv.reserve(m.uvs.size() * 2);
  for (const auto& t : m.uvs) uv.insert(uv.end(), {t[0], t[1]});
  const int tex = b.add_floats(uv, "VEC2", 34962);
  std::vector<uint8_t> jt;
  std::vector<float> wt;
  jt.reserve(m.joints.size() * 4);
  wt.reserve(m.weights.size() * 4);
  for (size_t v = 0; v < m.joints.size(); ++v) {
    jt.insert(jt.end(), m.joints[v].begin(), m.joints[v].end());
    wt.insert(wt.end(), m.weights[v].begin(), m.weights[v].end());
  }
  const int joints = b.add_uint8(jt, "VEC4", 34962);
  const int weights = b.add_floats(wt, "VEC4", 34962);
  const int idx = add_indices(b, m.indices, rig.rest.size());
  std::vector<float> ibm;
  for (const Mat4& g : rig.rest_world) {
    const Mat4 inv = rigid_inverse(g);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(float(inv(r, c)));  // column-major
  }
  const int ibm_acc = b.add_floats(ibm, "MAT4");
  int clip_times = -1, clip_rotations = -1;
  if (!d.clip_name.empty()) {
    std::vector<float> times, rotations;
    clip_keys(d, times, rotations);
    clip_times = b.add_floats(times, "SCALAR", 0, true);
    clip_rotations = b.add_floats(rotations, "VEC4");
  }
  b.finish();
  doc["meshes"].push_back(
      {{"name", d.mesh_name},
       {"primitives",
        ojson::array(
            {ojson{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", tex}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
                   {"indices", idx},
                   {"mode", 4}}})}});
  doc["skins"].push_back(
      {{"name", d.limb + "_skin"}, {"inverseBindMatrices", ibm_acc}, {"joints", ojson::array({1, 2, 3})}, {"skeleton", 1}});
  if (!d.clip_name.empty())  // node 2 is the torque joint
    doc["animations"] = ojson::array(
        {ojson{{"name", d.clip_name},
               {"channels", ojson::array({ojson{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}}})},
               {"samplers", ojson::array({ojson{{"input", clip_times}, {"interpolation", "LINEAR"}, {"output", clip_rotations}}})}}});
  write_glb_atomic(path, doc, bin);
}

void write_example(const std::string& path, const LimbRig& rig, const ExampleSpec& e, const std::vector<Vec3>& world) {
  const LimbDef& d = rig.def;
  ojson extras = {{"torque_joint", d.joints[1].name}, {"flexion_deg", json_number(e.flexion_deg)}, {"torque", json_number(e.torque)}};
  if (e.parent_deg != 0.0) extras["parent_joint"] = d.joints[0].name, extras["parent_turn_deg"] = json_number(e.parent_deg);
  if (e.twist_deg != 0.0) extras["twist_joint"] = d.joints[2].name, extras["twist_deg"] = json_number(e.twist_deg);
  ojson doc = base_document(d, e.flexion_deg * kDeg, false, extras, e.parent_deg * kDeg, e.twist_deg * kDeg);
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin);
  const std::vector<Vec3> stored = round_to_float(world);
  const int pos = b.add_floats(flatten(stored), "VEC3", 34962, true);
  const int nrm = b.add_floats(flatten(area_weighted_normals(stored, rig.mesh.indices, rig.mesh.weld)), "VEC3", 34962);
  const int idx = add_indices(b, rig.mesh.indices, stored.size());
  b.finish();
  doc["meshes"].push_back(
      {{"name", d.mesh_name},
       {"primitives", ojson::array({ojson{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}, {"mode", 4}}})}});
  write_glb_atomic(path, doc, bin);
}

std::string numbered(const std::string& folder, int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%03d.glb", i);
  return folder + "/" + buf;
}

}  // namespace

Limb parse_limb(const std::string& name) {
  if (name == "arm") return Limb::Arm;
  if (name == "leg") return Limb::Leg;
  throw Error("synth: unknown limb '" + name + "' (use arm or leg)");
}

namespace {

// What tells the arm and the leg apart; limb_def builds either from one of these.
struct LimbNumbers {
  const char* limb;
  const char* mesh_name;
  std::array<const char*, 3> joint_names;  // root, torque joint, end
  Vec3 root_translation;
  double root_turn_deg;               // the root's rest rotation is Rz(root_turn) · Ry(twist[0])
  std::array<double, 3> twist_deg;    // rest twist of each joint about its bone (+Y)
  std::array<double, 2> bone_length;  // the torque and end joints sit at (0, ℓ, 0) in their parent
  TubeSpec tube;
  std::array<double, 2> blend_half_width;
  MuscleParams muscle;  // side_angle follows from the rig (limb_def)
  double torque_max;
  int rings, segments;
};

// A-pose: the arm points out along +X and 35° down, twisted 40° about itself; elbow and wrist twist too.
const LimbNumbers kArm{
    "arm",
    "arm_mesh",
    {"shoulder", "elbow", "wrist"},
    Vec3(0.18, 1.40, 0.0),
    -125.0,
    {40.0, 25.0, -30.0},
    {0.33, 0.27},
    TubeSpec{0.794,
             {{0.0, 0.052},
              {0.08, 0.050},
              {0.18, 0.046},
              {0.30, 0.040},
              {0.33, 0.039},
              {0.40, 0.042},
              {0.50, 0.035},
              {0.60, 0.028},
              {0.68, 0.032},
              {0.794, 0.026}},
             0.05,
             0.025,
             0.06,
             0.025},
    {0.09, 0.04},
    // Elbow flexor moment arm: ~2 cm extended, ~4.5 cm at 90°.
    MuscleParams{"biceps brachii", 0.020, 0.025, 90.0 * kDeg, 2100.0, 0.30, 0.5, 0.7, 0.22, 0.024, 0.18, 0.0, 65.0 * kDeg},
    40.0,
    40,
    24};

// Hanging down (−Y) with 4° of abduction, twisted −15° about itself; knee and ankle twist too.
const LimbNumbers kLeg{"leg",
                       "leg_mesh",
                       {"hip", "knee", "ankle"},
                       Vec3(0.09, 1.05, 0.0),
                       176.0,
                       {-15.0, -20.0, 12.0},
                       {0.46, 0.45},
                       TubeSpec{1.015,
                                {{0.0, 0.080},
                                 {0.12, 0.076},
                                 {0.26, 0.066},
                                 {0.40, 0.054},
                                 {0.46, 0.050},
                                 {0.54, 0.052},
                                 {0.62, 0.051},
                                 {0.78, 0.038},
                                 {0.91, 0.030},
                                 {0.96, 0.036},
                                 {1.015, 0.034}},
                                0.07,
                                0.03,
                                0.07,
                                0.02},
                       {0.10, 0.05},
                       // Knee flexor moment arm: ~3 cm extended, ~5 cm near 65°.
                       MuscleParams{"hamstrings", 0.028, 0.022, 65.0 * kDeg, 4500.0, 0.25, 0.5, 0.6, 0.30, 0.032, 0.25, 0.0, 60.0 * kDeg},
                       120.0,
                       48,
                       28};

}  // namespace

LimbDef limb_def(Limb which) {
  LimbDef d;
  const Vec3 Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  const LimbNumbers& n = which == Limb::Arm ? kArm : kLeg;
  d.limb = n.limb;
  d.mesh_name = n.mesh_name;
  d.joints = {JointDef{n.joint_names[0], n.root_translation, axis_angle(n.root_turn_deg, Z) * axis_angle(n.twist_deg[0], Y)},
              JointDef{n.joint_names[1], Vec3(0.0, n.bone_length[0], 0.0), axis_angle(n.twist_deg[1], Y)},
              JointDef{n.joint_names[2], Vec3(0.0, n.bone_length[1], 0.0), axis_angle(n.twist_deg[2], Y)}};
  d.tube = n.tube;
  d.blend_half_width = n.blend_half_width;
  d.muscle = n.muscle;
  d.flex_min_deg = 0.0;
  d.flex_max_deg = 120.0;
  d.torque_min = 0.0;
  d.torque_max = n.torque_max;
  d.rings = n.rings;
  d.segments = n.segments;
  d.angles = 6;
  d.torques = 5;
  if (which == Limb::Arm) {  // a biceps curl over the examples' flexion range, for `torqueskin torque`
    d.clip_name = "curl_10kg";
    d.clip_peak_deg = d.flex_max_deg;
    d.clip_seconds = 3.0;
  }
  finish_limb_def(d);
  return d;
}

void finish_limb_def(LimbDef& d) {
  // The flexor lies on the side the child bone folds towards: the torque joint's local +Z, seen from
  // the limb (root) frame.
  const Vec3 side = d.joints[1].rotation * Vec3::UnitZ();
  d.muscle.side_angle = std::atan2(side.x(), side.z());
  check_straight_chain(d);
}

Quat flexed_rotation(const LimbDef& def, double flexion) {
  return def.joints[1].rotation * Quat(Eigen::AngleAxisd(flexion, Vec3::UnitX()));
}

Quat parent_rotation(const LimbDef& def, double parent_angle) {
  return def.joints[0].rotation * Quat(Eigen::AngleAxisd(parent_angle, Vec3::UnitX()));
}

Quat twisted_rotation(const LimbDef& def, double twist) { return def.joints[2].rotation * Quat(Eigen::AngleAxisd(twist, Vec3::UnitY())); }

std::array<Mat4, 3> joint_world(const LimbDef& def, double flexion, double parent_angle, double twist) {
  std::array<Mat4, 3> g;
  // At ψ = 0 and ω = 0 the root and the end keep their stored rest rotations exactly (the arm's and
  // leg's bytes).
  const Quat root = parent_angle == 0.0 ? def.joints[0].rotation : parent_rotation(def, parent_angle);
  const Quat end = twist == 0.0 ? def.joints[2].rotation : twisted_rotation(def, twist);
  g[0] = trs(def.joints[0].translation, root.normalized());
  g[1] = g[0] * trs(def.joints[1].translation, flexed_rotation(def, flexion).normalized());
  g[2] = g[1] * trs(def.joints[2].translation, end.normalized());
  return g;
}

LimbRig build_limb_rig(const LimbDef& def, int rings, int segments) {
  LimbRig rig;
  rig.def = def;
  check_straight_chain(def);
  const double u_mid = def.joints[1].translation.y();
  const double u_end = u_mid + def.joints[2].translation.y();
  rig.mesh = build_limb_mesh(
      def.tube, {JointBlend{u_mid, def.blend_half_width[0]}, JointBlend{u_end + def.end_blend_offset, def.blend_half_width[1]}}, rings,
      segments);
  rig.rest_world = joint_world(def, 0.0);
  const Mat4& root = rig.rest_world[0];
  std::vector<Vec3> world(rig.mesh.positions.size());
  for (size_t v = 0; v < world.size(); ++v) world[v] = root.block<3, 3>(0, 0) * rig.mesh.positions[v] + root.block<3, 1>(0, 3);
  rig.rest = round_to_float(world);
  rig.rest_normals = area_weighted_normals(rig.rest, rig.mesh.indices, rig.mesh.weld);
  return rig;
}

std::vector<Vec3> example_positions(const LimbRig& rig, double flexion, double torque, double parent_angle, double twist) {
  const LimbDef& d = rig.def;
  const BellyState rest = belly_state(d.muscle, 0.0, 0.0);
  const BellyState now = belly_state(d.muscle, flexion, torque);
  const Mat3 root = rig.rest_world[0].block<3, 3>(0, 0);
  std::vector<Vec3> displaced = rig.rest;
  for (size_t v = 0; v < displaced.size(); ++v) {
    const double off = skin_offset(d.muscle, now, rest, rig.mesh.axial[v], rig.mesh.around[v]);
    if (off == 0.0) continue;
    const double psi = rig.mesh.around[v];
    displaced[v] += root * Vec3(off * std::sin(psi), 0.0, off * std::cos(psi));
  }
  const std::array<Mat4, 3> posed = joint_world(d, flexion, parent_angle, twist);
  std::vector<Mat4> skin(3);
  for (int j = 0; j < 3; ++j) skin[j] = posed[j] * rigid_inverse(rig.rest_world[j]);
  return dual_quaternion_skin(displaced, rig.mesh.joints, rig.mesh.weights, skin);
}

SamplePlan plan_samples(const LimbDef& def, int angles, int torques) {
  if (angles < 2) throw Error("synth: --angles must be at least 2 (got " + std::to_string(angles) + ")");
  if (torques < 2) throw Error("synth: --torques must be at least 2, the minimum and the maximum (got " + std::to_string(torques) + ")");
  if (int64_t(angles) * torques > kMaxExamples)
    throw Error("synth: " + std::to_string(angles) + " angles x " + std::to_string(torques) + " torques is more than " +
                std::to_string(kMaxExamples) + " examples");
  SamplePlan plan;
  const double dphi = (def.flex_max_deg - def.flex_min_deg) / (angles - 1);
  const double dtau = (def.torque_max - def.torque_min) / (torques - 1);
  for (int k = 0; k < angles; ++k) {
    // The last angle and torque are set exactly so min and max sit on the grid without rounding.
    const double phi = k + 1 == angles ? def.flex_max_deg : def.flex_min_deg + k * dphi;
    for (int j = 0; j < torques; ++j) {
      const double tau = j + 1 == torques ? def.torque_max : def.torque_min + j * dtau;
      plan.examples.push_back({numbered("examples", int(plan.examples.size())), phi, tau});
    }
  }
  // Held-out: at the middle of each gap between training angles, two torques inside two different
  // torque intervals of the training grid, at a fraction f of the interval, rounded to 0.01 N*m.
  const int gaps = torques - 1;
  const int hop = std::max(1, gaps / 2);
  const double fractions[3] = {0.5, 0.25, 0.75};
  for (int k = 0; k + 1 < angles; ++k) {
    const double phi = def.flex_min_deg + (k + 0.5) * dphi;
    for (int i = 0; i < 2; ++i) {
      const int interval = (k + i * hop) % gaps;
      const double f = fractions[(k + i) % 3];
      const double tau = std::round((def.torque_min + (interval + f) * dtau) * 100.0) / 100.0;
      plan.heldout.push_back({numbered("heldout", int(plan.heldout.size())), phi, tau});
    }
  }
  return plan;
}

std::vector<ExampleSpec> plan_parent_heldout(const LimbDef& def) {
  const double quarter_fractions[4] = {0.25, 0.75, 0.5, 1.0};  // of the torque range, one per flexion
  std::vector<ExampleSpec> plan;
  for (double turn : kParentTurnsDeg)
    for (int k = 0; k < 4; ++k) {
      const double phi = def.flex_min_deg + (k + 0.5) * (def.flex_max_deg - def.flex_min_deg) / 4.0;
      const double tau = std::round((def.torque_min + quarter_fractions[k] * (def.torque_max - def.torque_min)) * 100.0) / 100.0;
      plan.push_back({numbered("heldout_parent", int(plan.size())), phi, tau, turn});
    }
  return plan;
}

void check_synth_options(const std::string& dir, const SynthOptions& o) {
  if (dir.empty()) throw Error("synth: no output folder given");
  if (o.rings < 0 || o.segments < 0 || o.angles < 0 || o.torques < 0) throw Error("synth: sizes must not be negative");
}

SynthResult write_limb_files(const LimbRig& rig, const SamplePlan& plan, const std::vector<ExampleSpec>& parent_plan,
                             const std::string& dir) {
  const LimbDef& def = rig.def;
  const fs::path root(dir);
  make_sample_dir(root / "examples");
  make_sample_dir(root / "heldout");
  make_sample_dir(root / "heldout_parent");
  write_rig((root / "rig.glb").string(), rig);
  for (const auto* specs : {&plan.examples, &plan.heldout, &parent_plan})
    for (const ExampleSpec& e : *specs)
      write_example((root / e.file).string(), rig, e,
                    example_positions(rig, e.flexion_deg * kDeg, e.torque, e.parent_deg * kDeg, e.twist_deg * kDeg));
  // Manifests last: a manifest on disk means every file it lists is complete.
  write_sample_manifest((root / "manifest.json").string(), "rig.glb", def.mesh_name, def.joints[1].name, def.torque_min, def.torque_max,
                        plan.examples);
  write_sample_manifest((root / "heldout.json").string(), "rig.glb", def.mesh_name, def.joints[1].name, def.torque_min, def.torque_max,
                        plan.heldout);
  write_parent_manifests(root, "rig.glb", def.mesh_name, def.joints[1].name, def.torque_min, def.torque_max, parent_plan);
  remove_stale_examples(root / "examples", plan.examples);
  remove_stale_examples(root / "heldout", plan.heldout);

  SynthResult r;
  r.dir = dir;
  r.vertices = int(rig.rest.size());
  r.triangles = int(rig.mesh.indices.size() / 3);
  r.examples = int(plan.examples.size());
  r.heldout = int(plan.heldout.size());
  r.heldout_parent = int(parent_plan.size());
  return r;
}

SynthResult write_limb_samples(Limb which, const std::string& dir, const SynthOptions& o) {
  check_synth_options(dir, o);
  const LimbDef def = limb_def(which);
  const SamplePlan plan = plan_samples(def, o.angles ? o.angles : def.angles, o.torques ? o.torques : def.torques);
  const LimbRig rig = build_limb_rig(def, o.rings ? o.rings : def.rings, o.segments ? o.segments : def.segments);
  return write_limb_files(rig, plan, plan_parent_heldout(def), dir);
}

}  // namespace tsk::synth
