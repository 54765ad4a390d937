#include "synth/makehuman_sample.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "synth/angles.h"
#include "synth/limb_samples.h"
#include "synth/makehuman_gltf.h"
#include "synth/makehuman_rig.h"
#include "synth/muscle_model.h"
#include "synth/sample_files.h"

namespace tsk::synth {

namespace fs = std::filesystem;
using namespace makehuman;

namespace {
constexpr const char* kGenerator = "torqueskin synth makehuman";
constexpr const char* kTorqueJoint = "lowerarm_r";
constexpr const char* kParentJoint = "upperarm_r";
constexpr const char* kTarget = "targets/arms/r-upperarm-muscle-incr.target.gz";
constexpr double kFlexMaxDeg = 120.0, kTorqueMax = 40.0;  // the arm sample's ranges (samples/README.md)
}  // namespace

MakehumanResult write_makehuman_sample(const std::string& dir, const MakehumanOptions& o) {
  if (dir.empty()) throw Error("synth makehuman: no output folder given");
  if (o.data.empty()) throw Error("synth makehuman: give the MakeHuman_MPFB2 data folder with --data");
  if (o.angles < 0 || o.torques < 0) throw Error("synth makehuman: sizes must not be negative");
  const fs::path data(o.data);
  MakehumanResult r;
  r.dir = dir;

  // --- Mesh: the body group, one glTF vertex per OBJ vertex (no UV seams, so no splitting).
  const fs::path obj_file = data / "3dobjs" / "base.obj", groups_file = data / "mesh_metadata" / "basemesh_vertex_groups.json";
  const Obj obj = read_obj(obj_file);
  const ojson groups = read_json(groups_file);
  const BodyMesh body = read_body_mesh(obj, groups, obj_file, groups_file);
  const size_t nv = body.nv;

  // --- Skeleton.
  const fs::path rig_file = data / "rigs" / "standard" / "rig.game_engine.json";
  const Rig rig = read_rig(rig_file, obj.v, groups, groups_file);
  const int nb = int(rig.bones.size());
  if (nb > 256) throw Error(rig_file.string() + ": more than 256 bones do not fit UNSIGNED_BYTE joints");
  const int J = rig.find(kTorqueJoint), P = rig.find(kParentJoint);
  if (J < 0 || P < 0 || rig.bones[J].parent != P)
    throw Error(rig_file.string() + ": expected bone '" + kTorqueJoint + "' with parent '" + kParentJoint + "'");
  const std::vector<Mat4> rest_world = rig.world();

  const SkinWeights sw = read_skin_weights(data / "rigs" / "standard" / "weights.game_engine.json", rig, nv);
  r.max_influences = sw.max_influences;
  const MuscleTarget muscle_target = read_muscle_target(data / kTarget, nv);
  const std::vector<Vec3>& target = muscle_target.offsets;
  r.target_vertices = muscle_target.vertices;
  r.target_max_offset = muscle_target.max_offset;

  // --- Flexion: lowerarm_r turns about the normal of the plane of the two arm bones (within ~13° of
  // its own +X, the rig's hinge), so the flexion is exactly the angle between the bones.
  const Vec3 yu = rest_world[P].block<3, 1>(0, 1), yl = rest_world[J].block<3, 1>(0, 1);
  const Vec3 hinge = yu.cross(yl).normalized();
  r.rest_flexion_deg = std::atan2(yu.cross(yl).norm(), yu.dot(yl)) / kDeg;
  const Vec3 axis_parent = (rest_world[P].block<3, 3>(0, 0).transpose() * hinge).normalized();
  auto flexed = [&](double flexion_deg) {
    return canonical(Quat(Eigen::AngleAxisd((flexion_deg - r.rest_flexion_deg) * kDeg, axis_parent)) * rig.bones[J].rotation);
  };
  // The bones below J (and for heldout_parent below P): the ones whose skinning matrix leaves identity.
  const std::vector<bool> moves = rig.subtree(J), moves_parent = rig.subtree(P);
  // heldout_parent: upperarm_r turned about the same hinge as the flexion (in its own frame), the arm
  // swinging forward in the plane of its two bones.
  auto parent_turned = [&](double turn_deg) {
    return canonical(rig.bones[P].rotation * Quat(Eigen::AngleAxisd(turn_deg * kDeg, axis_parent)));
  };

  // Bulge factor: the biceps model's crest thickening ρ(φ, τ) − ρ0 (active through the activation,
  // passive through the flexion), normalised to 1 at the largest flexion and torque.
  const MuscleParams muscle = limb_def(Limb::Arm).muscle;
  LimbDef plan_def;
  plan_def.flex_min_deg = 0.0;
  plan_def.flex_max_deg = kFlexMaxDeg;
  plan_def.torque_min = 0.0;
  plan_def.torque_max = kTorqueMax;
  const SamplePlan plan = plan_samples(plan_def, o.angles ? o.angles : 6, o.torques ? o.torques : 5);
  const std::vector<ExampleSpec> parent_plan = plan_parent_heldout(plan_def);
  const double rho0 = belly_state(muscle, 0.0, 0.0).radius;
  const double full = belly_state(muscle, kFlexMaxDeg * kDeg, kTorqueMax).radius - rho0;
  auto bulge = [&](double flexion_deg, double torque) { return (belly_state(muscle, flexion_deg * kDeg, torque).radius - rho0) / full; };

  // The licence files copied beside the sample, read now so that they are inputs before any output.
  const std::vector<std::pair<std::string, std::string>> notices = read_notices(data);

  // --- Files: none is written when one would replace a file read under --data.
  const fs::path root(dir);
  std::vector<std::string> outputs{"rig.glb", "manifest.json", "heldout.json", "heldout_parent.json"};
  for (double turn : kParentTurnsDeg) outputs.push_back(parent_turn_manifest_name(turn));
  for (const auto* specs : {&plan.examples, &plan.heldout, &parent_plan})
    for (const ExampleSpec& e : *specs) outputs.push_back(e.file);
  for (const auto& notice : notices) outputs.push_back(notice.first);
  check_sample_outputs(root, outputs);
  make_sample_dir(root / "examples");
  make_sample_dir(root / "heldout");
  make_sample_dir(root / "heldout_parent");
  write_rig_glb(root / "rig.glb", rig, body, sw, rest_world, kGenerator);
  auto write_example = [&](const ExampleSpec& e) {
    const Quat q = flexed(e.flexion_deg);
    const bool turned = e.parent_deg != 0.0;
    const Quat qp = turned ? parent_turned(e.parent_deg) : rig.bones[P].rotation;
    std::vector<Quat> rotations = rig.rest_rotations();
    rotations[J] = q;
    rotations[P] = qp;
    const std::vector<Mat4> world = rig.world(rotations);
    const double a = bulge(e.flexion_deg, e.torque);
    std::vector<Vec3> shape(nv);
    for (size_t i = 0; i < nv; ++i) shape[i] = body.rest[i] + a * target[i];
    const std::vector<Vec3> y = skin_dual_quaternion(body, sw, shape, rest_world, turned ? moves_parent : moves, world);
    // The largest skin change of the training and held-out sets (the parent's turn would swamp it).
    if (!turned)
      for (size_t i = 0; i < nv; ++i) r.max_skin_change = std::max(r.max_skin_change, (y[i] - body.rest[i]).norm());
    ojson extras = {{"torque_joint", kTorqueJoint},
                    {"flexion_deg", json_number(e.flexion_deg)},
                    {"torque", json_number(e.torque)},
                    {"bulge", bulge(e.flexion_deg, e.torque)}};
    if (turned) extras["parent_joint"] = kParentJoint, extras["parent_turn_deg"] = json_number(e.parent_deg);
    write_example_glb(root / e.file, rig, body, rotations, y, extras, kGenerator);
  };
  for (const auto* specs : {&plan.examples, &plan.heldout, &parent_plan})
    for (const ExampleSpec& e : *specs) write_example(e);
  for (const auto& [name, bytes] : notices) {
    write_file_atomic((root / name).string(), bytes);
    r.copied.push_back(name);
  }
  // Manifests last: a manifest on disk means its files are complete.
  write_sample_manifest((root / "manifest.json").string(), "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, plan.examples);
  write_sample_manifest((root / "heldout.json").string(), "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, plan.heldout);
  remove_stale_examples(root / "examples", plan.examples);
  write_parent_manifests(root, "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, parent_plan);
  remove_stale_examples(root / "heldout", plan.heldout);

  r.vertices = int(nv);
  r.triangles = int(body.tris.size());
  r.joints = nb;
  r.examples = int(plan.examples.size());
  r.heldout = int(plan.heldout.size());
  r.heldout_parent = int(parent_plan.size());
  return r;
}

}  // namespace tsk::synth
