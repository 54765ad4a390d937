#include "synth/makehuman_body_sample.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "synth/angles.h"
#include "synth/channel_design.h"
#include "synth/limb_samples.h"
#include "synth/makehuman_gltf.h"
#include "synth/makehuman_rig.h"
#include "synth/muscle_model.h"
#include "synth/sample_files.h"
#include "util/gltf_builder.h"

namespace tsk::synth {

namespace fs = std::filesystem;
using namespace makehuman;

namespace {

constexpr const char* kGenerator = "torqueskin synth makehuman --body";
constexpr int kDefaultExamples = 60, kDefaultHeldout = 20;
constexpr uint64_t kTrainingSeed = 15, kHeldoutSeed = 1015;  // issue 15; any fixed seeds would do
constexpr int kSwapsPerCell = 400;                           // design exchanges per (row × column)

// One kind of joint motion, for both sides ("X" in the names is l or r).
struct ChannelKind {
  const char* joint;   // bone whose head is the joint: lowerarm_X
  const char* motion;  // what the angle measures
  // The angle: a turn about the world axis bone × `towards` (the bone's rest +Y turned towards that
  // direction). For the elbow the direction is −(the parent bone's +Y) and the angle is the absolute
  // flexion between the two bones (as in the one-arm sample); otherwise it is the turn beyond rest.
  enum { TowardsParent, Forward, Backward, Down } towards;
  double angle_min_deg, angle_max_deg;
  double torque_max;                 // N*m (min 0: the muscle only pulls)
  Limb muscle;                       // whose muscle model (muscle_model.h) maps (angle, torque) to the bulge
  std::vector<const char*> targets;  // under the data folder, X = side
};

const std::vector<ChannelKind>& channel_kinds() {
  static const std::vector<ChannelKind> kinds{
      {"lowerarm_X",
       "elbow flexion (angle between upperarm and lowerarm)",
       ChannelKind::TowardsParent,
       0.0,
       120.0,
       40.0,
       Limb::Arm,
       {"targets/arms/X-upperarm-muscle-incr.target.gz", "targets/arms/X-lowerarm-muscle-incr.target.gz"}},
      {"upperarm_X",
       "shoulder flexion (arm forward, beyond rest)",
       ChannelKind::Forward,
       0.0,
       60.0,
       60.0,
       Limb::Arm,
       {"targets/arms/X-upperarm-shoulder-muscle-incr.target.gz"}},
      {"calf_X",
       "knee flexion (shank back, beyond rest)",
       ChannelKind::Backward,
       0.0,
       90.0,
       120.0,
       Limb::Leg,
       {"targets/legs/X-upperleg-muscle-incr.target.gz"}},
      {"foot_X",
       "ankle plantarflexion (toes down, beyond rest)",
       ChannelKind::Down,
       0.0,
       40.0,
       120.0,
       Limb::Leg,
       {"targets/legs/X-lowerleg-muscle-incr.target.gz"}},
  };
  return kinds;
}

std::string sided(const char* name, char side) {
  std::string s(name);
  for (char& c : s)
    if (c == 'X') c = side;
  return s;
}

// A channel as built on the rig.
struct Channel {
  MakehumanBodyChannel info;
  int bone = -1;
  Vec3 axis_parent;  // the turn's axis in the parent bone's frame
  double rest_angle_deg = 0;
  MuscleParams muscle;
  double model_flex_max_deg = 0, model_torque_max = 0;  // the muscle model's sampled ranges (LimbDef)
  double rho0 = 0, full = 0;                            // rest radius and the thickening at both maxima
  std::vector<MuscleTarget> targets;
  // Bulge factor a(φ, τ) = (ρ − ρ0) / (ρ(max, max) − ρ0) with the channel's ranges mapped linearly
  // onto the muscle model's (for the elbow the two coincide: the one-arm sample's a).
  double bulge(double angle_deg, double torque) const {
    const double u = (angle_deg - info.angle_min_deg) / (info.angle_max_deg - info.angle_min_deg);
    const double phi = u * model_flex_max_deg * kDeg, tau = torque / info.torque_max * model_torque_max;
    return (belly_state(muscle, phi, tau).radius - rho0) / full;
  }
  Quat rotation(const Rig& rig, double angle_deg) const {
    return canonical(Quat(Eigen::AngleAxisd((angle_deg - rest_angle_deg) * kDeg, axis_parent)) * rig.bones[size_t(bone)].rotation);
  }
};

std::vector<Channel> build_channels(const Rig& rig, const std::vector<Mat4>& rest_world, const fs::path& data, size_t nv,
                                    const fs::path& rig_file) {
  std::vector<Channel> out;
  for (const ChannelKind& k : channel_kinds())
    for (char side : {'r', 'l'}) {
      Channel c;
      c.info.joint = sided(k.joint, side);
      c.info.motion = k.motion;
      c.info.angle_min_deg = k.angle_min_deg;
      c.info.angle_max_deg = k.angle_max_deg;
      c.info.torque_min = 0.0;
      c.info.torque_max = k.torque_max;
      c.bone = rig.find(c.info.joint);
      if (c.bone < 0 || rig.bones[size_t(c.bone)].parent < 0)
        throw Error(rig_file.string() + ": expected bone '" + c.info.joint + "' with a parent (the game-engine rig)");
      const int parent = rig.bones[size_t(c.bone)].parent;
      const Vec3 d = rest_world[size_t(c.bone)].block<3, 1>(0, 1), yp = rest_world[size_t(parent)].block<3, 1>(0, 1);
      const Vec3 towards = k.towards == ChannelKind::TowardsParent ? Vec3(-yp)
                           : k.towards == ChannelKind::Forward     ? Vec3::UnitZ()
                           : k.towards == ChannelKind::Backward    ? Vec3(-Vec3::UnitZ())
                                                                   : Vec3(-Vec3::UnitY());
      const Vec3 axis = d.cross(towards);
      if (!(axis.norm() > 1e-6)) throw Error(rig_file.string() + ": bone '" + c.info.joint + "' points along its turn direction");
      c.axis_parent = (rest_world[size_t(parent)].block<3, 3>(0, 0).transpose() * axis.normalized()).normalized();
      if (k.towards == ChannelKind::TowardsParent) c.rest_angle_deg = std::atan2(yp.cross(d).norm(), yp.dot(d)) / kDeg;
      c.info.rest_angle_deg = c.rest_angle_deg;
      const LimbDef def = limb_def(k.muscle);
      c.muscle = def.muscle;
      c.model_flex_max_deg = def.flex_max_deg;
      c.model_torque_max = def.torque_max;
      c.rho0 = belly_state(c.muscle, 0.0, 0.0).radius;
      c.full = belly_state(c.muscle, c.model_flex_max_deg * kDeg, c.model_torque_max).radius - c.rho0;
      std::vector<bool> region(nv, false);
      for (const char* t : k.targets) {
        const std::string file = sided(t, side);
        c.targets.push_back(read_muscle_target(data / file, nv));
        c.info.targets.push_back({file, c.targets.back().vertices, c.targets.back().max_offset});
        for (size_t i = 0; i < nv; ++i)
          if (c.targets.back().offsets[i] != Vec3::Zero()) region[i] = true;
      }
      c.info.region_vertices = int(std::count(region.begin(), region.end(), true));
      out.push_back(std::move(c));
    }
  return out;
}

// One example: per channel its angle (deg) and torque (N·m).
struct BodyExample {
  std::string file;
  std::vector<double> angle, torque;
};

// To 0.01: the double nearest the two-decimal value (an integer over 100), so that it prints as such.
double round_cents(double v) { return std::round(v * 100.0) / 100.0; }

// `rows` examples from a decorrelated Latin hypercube over 2 columns per channel (angle, torque).
// Training levels k / (n − 1) of each range (so each column meets its minimum and maximum); held-out
// levels (k + ½) / n, none of which is a training level (n_train − 1 odd multiples vs even ones).
std::vector<BodyExample> plan_examples(const std::vector<Channel>& channels, int rows, bool heldout, uint64_t seed,
                                       const std::string& folder) {
  const int nc = int(channels.size());
  const auto design = decorrelated_latin_hypercube(rows, 2 * nc, seed, kSwapsPerCell * rows * 2 * nc);
  std::vector<BodyExample> out(static_cast<size_t>(rows));
  for (int i = 0; i < rows; ++i) {
    BodyExample& e = out[size_t(i)];
    char name[32];
    std::snprintf(name, sizeof name, "%s/%03d.glb", folder.c_str(), i);
    e.file = name;
    for (int c = 0; c < nc; ++c) {
      const MakehumanBodyChannel& ch = channels[size_t(c)].info;
      auto level = [&](int col) {
        const int k = design[size_t(col)][size_t(i)];
        return heldout ? (k + 0.5) / rows : double(k) / (rows - 1);
      };
      e.angle.push_back(round_cents(ch.angle_min_deg + level(2 * c) * (ch.angle_max_deg - ch.angle_min_deg)));
      e.torque.push_back(round_cents(ch.torque_min + level(2 * c + 1) * (ch.torque_max - ch.torque_min)));
    }
  }
  return out;
}

double max_correlation(const std::vector<BodyExample>& examples, bool with_angles) {
  std::vector<std::vector<double>> cols;
  const size_t nc = examples.empty() ? 0 : examples[0].torque.size();
  for (size_t c = 0; c < nc; ++c) {
    std::vector<double> t, a;
    for (const BodyExample& e : examples) t.push_back(e.torque[c]), a.push_back(e.angle[c]);
    cols.push_back(t);
    if (with_angles) cols.push_back(a);
  }
  return max_abs_correlation(cols);
}

// The multi-channel manifest: "torques" lists the channels, each example names a torque for each.
void write_body_manifest(const fs::path& path, const std::vector<Channel>& channels, const std::vector<BodyExample>& examples) {
  ojson m;
  m["rig"] = "rig.glb";
  m["mesh"] = kMeshName;
  ojson torques = ojson::array();
  for (const Channel& c : channels)
    torques.push_back(
        {{"joint", c.info.joint}, {"min", json_number(c.info.torque_min)}, {"max", json_number(c.info.torque_max)}, {"unit", "N*m"}});
  m["torques"] = torques;
  ojson list = ojson::array();
  for (const BodyExample& e : examples) {
    ojson t = ojson::object();
    for (size_t c = 0; c < channels.size(); ++c) t[channels[c].info.joint] = json_number(e.torque[c]);
    list.push_back({{"file", e.file}, {"torque", t}});
  }
  m["examples"] = list;
  write_file_atomic(path.string(), m.dump(2) + "\n");
}

// The numbered files remove_stale_examples keeps.
std::vector<ExampleSpec> file_specs(const std::vector<BodyExample>& examples) {
  std::vector<ExampleSpec> out;
  for (const BodyExample& e : examples) out.push_back(ExampleSpec{e.file});
  return out;
}

}  // namespace

MakehumanBodyResult write_makehuman_body_sample(const std::string& dir, const MakehumanBodyOptions& o) {
  if (dir.empty()) throw Error("synth makehuman --body: no output folder given");
  if (o.data.empty()) throw Error("synth makehuman --body: give the MakeHuman_MPFB2 data folder with --data");
  const int n_train = o.examples ? o.examples : kDefaultExamples, n_held = o.heldout ? o.heldout : kDefaultHeldout;
  if (n_train < 2 || n_held < 2 || n_train > 1000 || n_held > 1000)
    throw Error("synth makehuman --body: give 2 to 1000 training and held-out examples");
  const fs::path data(o.data);
  MakehumanBodyResult r;
  r.dir = dir;

  // --- The body, rig and weights, read as the one-arm sample reads them.
  const fs::path obj_file = data / "3dobjs" / "base.obj", groups_file = data / "mesh_metadata" / "basemesh_vertex_groups.json";
  const Obj obj = read_obj(obj_file);
  const ojson groups = read_json(groups_file);
  const BodyMesh body = read_body_mesh(obj, groups, obj_file, groups_file);
  const size_t nv = body.nv;
  const fs::path rig_file = data / "rigs" / "standard" / "rig.game_engine.json";
  const Rig rig = read_rig(rig_file, obj.v, groups, groups_file);
  const int nb = int(rig.bones.size());
  if (nb > 256) throw Error(rig_file.string() + ": more than 256 bones do not fit UNSIGNED_BYTE joints");
  const std::vector<Mat4> rest_world = rig.world();
  const SkinWeights sw = read_skin_weights(data / "rigs" / "standard" / "weights.game_engine.json", rig, nv);
  r.max_influences = sw.max_influences;

  // --- Channels: joints, their turn axes, muscle models and targets; the regions they share.
  const std::vector<Channel> channels = build_channels(rig, rest_world, data, nv, rig_file);
  for (const Channel& c : channels) r.channels.push_back(c.info);
  std::vector<bool> moves(size_t(nb), false);
  for (const Channel& c : channels) {
    const std::vector<bool> s = rig.subtree(c.bone);
    for (int b = 0; b < nb; ++b) moves[size_t(b)] = moves[size_t(b)] || s[size_t(b)];
  }
  for (size_t a = 0; a < channels.size(); ++a)
    for (size_t b = a + 1; b < channels.size(); ++b) {
      int shared = 0;
      for (size_t i = 0; i < nv; ++i) {
        auto in = [&](const Channel& c) {
          return std::any_of(c.targets.begin(), c.targets.end(), [&](const MuscleTarget& t) { return t.offsets[i] != Vec3::Zero(); });
        };
        if (in(channels[a]) && in(channels[b])) ++shared;
      }
      if (shared) r.overlaps.push_back({channels[a].info.joint, channels[b].info.joint, shared});
    }

  // --- The design.
  const std::vector<BodyExample> train = plan_examples(channels, n_train, false, kTrainingSeed, "examples");
  const std::vector<BodyExample> held = plan_examples(channels, n_held, true, kHeldoutSeed, "heldout");
  r.max_torque_correlation = max_correlation(train, false);
  r.max_design_correlation = max_correlation(train, true);
  r.max_heldout_torque_correlation = max_correlation(held, false);

  const std::vector<std::pair<std::string, std::string>> notices = read_notices(data);

  // --- Files: none is written when one would replace a file read under --data.
  const fs::path root(dir);
  std::vector<std::string> outputs{"rig.glb", "manifest.json", "heldout.json"};
  for (const auto* set : {&train, &held})
    for (const BodyExample& e : *set) outputs.push_back(e.file);
  for (const auto& notice : notices) outputs.push_back(notice.first);
  check_sample_outputs(root, outputs);
  make_sample_dir(root / "examples");
  make_sample_dir(root / "heldout");
  write_rig_glb(root / "rig.glb", rig, body, sw, rest_world, kGenerator);
  auto write_example = [&](const BodyExample& e) {
    std::vector<Quat> rotations = rig.rest_rotations();
    std::vector<Vec3> shape = body.rest;
    ojson extras = ojson::object();
    for (size_t c = 0; c < channels.size(); ++c) {
      const Channel& ch = channels[c];
      rotations[size_t(ch.bone)] = ch.rotation(rig, e.angle[c]);
      const double a = ch.bulge(e.angle[c], e.torque[c]);
      for (const MuscleTarget& t : ch.targets)
        for (size_t i = 0; i < nv; ++i) shape[i] += a * t.offsets[i];
      extras[ch.info.joint] = {{"angle_deg", json_number(e.angle[c])}, {"torque", json_number(e.torque[c])}, {"bulge", a}};
    }
    const std::vector<Vec3> y = skin_dual_quaternion(body, sw, shape, rest_world, moves, rig.world(rotations));
    for (size_t i = 0; i < nv; ++i) r.max_skin_change = std::max(r.max_skin_change, (y[i] - body.rest[i]).norm());
    write_example_glb(root / e.file, rig, body, rotations, y, ojson{{"channels", extras}}, kGenerator);
  };
  for (const auto* set : {&train, &held})
    for (const BodyExample& e : *set) write_example(e);
  for (const auto& [name, bytes] : notices) {
    write_file_atomic((root / name).string(), bytes);
    r.copied.push_back(name);
  }
  // Manifests last: a manifest on disk means its files are complete.
  write_body_manifest(root / "manifest.json", channels, train);
  write_body_manifest(root / "heldout.json", channels, held);
  remove_stale_examples(root / "examples", file_specs(train));
  remove_stale_examples(root / "heldout", file_specs(held));

  r.vertices = int(nv);
  r.triangles = int(body.tris.size());
  r.joints = nb;
  r.examples = n_train;
  r.heldout = n_held;
  return r;
}

}  // namespace tsk::synth
