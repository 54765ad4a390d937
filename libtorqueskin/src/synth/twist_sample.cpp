#include "synth/twist_sample.h"

#include <torqueskin/synth.h>

#include <cmath>

#include "synth/angles.h"

namespace tsk::synth {

namespace {
Quat axis_angle(double deg, const Vec3& axis) { return Quat(Eigen::AngleAxisd(deg * kDeg, axis)); }

double flexion_fraction(const LimbDef& d, double flexion_deg) { return (flexion_deg - d.flex_min_deg) / (d.flex_max_deg - d.flex_min_deg); }
}  // namespace

LimbDef twist_def() {
  const Vec3 Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  LimbDef d;
  d.limb = "twist";
  d.mesh_name = "forearm_mesh";
  // Placed where the arm sample's upper arm is 17 cm from its shoulder, in the arm's A-pose and with
  // its rest twists (non-identity, as the other samples).
  d.joints = {JointDef{"upper_arm", Vec3(0.32, 1.30, 0.0), axis_angle(-125.0, Z) * axis_angle(40.0, Y)},
              JointDef{"elbow", Vec3(0.0, 0.16, 0.0), axis_angle(25.0, Y)}, JointDef{"wrist", Vec3(0.0, 0.27, 0.0), axis_angle(-30.0, Y)}};
  // Distal upper arm, elbow, a forearm that tapers and flattens towards the wrist, a hand stub.
  d.tube = TubeSpec{
      0.49, {{0.0, 0.041}, {0.10, 0.040}, {0.16, 0.042}, {0.22, 0.041}, {0.32, 0.034}, {0.43, 0.027}, {0.46, 0.031}, {0.49, 0.026}},
      0.03, 0.025,
      0.12,  // a flattened section, so the twist shows in the shape, not only in the UVs
      0.02};
  // The elbow blends over ±5 cm; the wrist's twist over the forearm from 5 cm below the elbow to
  // 1 cm above the wrist (real pronation turns the radius about the ulna along the whole forearm).
  d.blend_half_width = {0.05, 0.105};
  d.end_blend_offset = -0.115;
  // The arm's biceps brachii, its belly (18 cm here, the distal part of the arm sample's 22 cm) on
  // the distal upper arm so it lies inside this shorter mesh.
  d.muscle = limb_def(Limb::Arm).muscle;
  d.muscle.belly_length = 0.18;
  d.muscle.belly_center = 0.10;
  d.flex_min_deg = 0.0;
  d.flex_max_deg = 120.0;
  d.torque_min = 0.0;
  d.torque_max = 40.0;
  d.rings = 160;  // 160 × 64: 20,480 triangles
  d.segments = 64;
  d.angles = 6;
  d.torques = 5;
  finish_limb_def(d);
  return d;
}

double twist_at(double x, double sign) { return sign * kMaxTwistDeg * std::cos(3.0 * kPi * x); }

SamplePlan plan_twist_samples(const LimbDef& def, int angles, int torques) {
  SamplePlan plan = plan_samples(def, angles, torques);
  // One twist per angle for the training examples, so each angle's torques share a pose (the blend
  // weights are fitted across torques at one pose).
  for (ExampleSpec& e : plan.examples) e.twist_deg = twist_at(flexion_fraction(def, e.flexion_deg));
  for (size_t i = 0; i < plan.heldout.size(); ++i)
    plan.heldout[i].twist_deg = twist_at(flexion_fraction(def, plan.heldout[i].flexion_deg), i % 2 ? -1.0 : 1.0);
  return plan;
}

std::vector<ExampleSpec> plan_twist_parent_heldout(const LimbDef& def) {
  std::vector<ExampleSpec> plan = plan_parent_heldout(def);
  for (ExampleSpec& e : plan) e.twist_deg = twist_at(flexion_fraction(def, e.flexion_deg));
  return plan;
}

SynthResult write_twist_samples(const std::string& dir, const SynthOptions& o) {
  check_synth_options(dir, o);
  const LimbDef def = twist_def();
  const SamplePlan plan = plan_twist_samples(def, o.angles ? o.angles : def.angles, o.torques ? o.torques : def.torques);
  const LimbRig rig = build_limb_rig(def, o.rings ? o.rings : def.rings, o.segments ? o.segments : def.segments);
  return write_limb_files(rig, plan, plan_twist_parent_heldout(def), dir);
}

}  // namespace tsk::synth
