// The sample limbs (`torqueskin synth arm|leg`): their definitions, posing, and the files the fitter
// reads (rig.glb, examples/NNN.glb, manifest.json, heldout/NNN.glb, heldout.json, heldout_parent/NNN.glb,
// heldout_parent*.json). The file contract
// and the muscle model are documented in samples/README.md.
//
// Rig conventions: three joints in a chain, root → torque joint → end (shoulder → elbow → wrist,
// hip → knee → ankle). Every joint's bone runs along its local +Y; the child joints sit at (0, ℓ, 0) in
// their parent's frame and have rest rotations that twist about that +Y (non-identity, so fitters must
// use rest-relative rotations); the root joint's rest rotation orients the whole limb in the world.
// Flexion φ of the torque joint: local rotation = rest rotation · Rx(φ), which folds the child bone
// towards the torque joint's local +Z, the side the flexor muscle lies on.
// (Limb, SynthOptions, SynthResult and write_limb_samples are public: <torqueskin/synth.h>.)
#pragma once
#include <torqueskin/synth.h>
#include <torqueskin/types.h>

#include <array>
#include <string>
#include <vector>

#include "synth/limb_mesh.h"
#include "synth/muscle_model.h"

namespace tsk::synth {

struct JointDef {
  std::string name;
  Vec3 translation = Vec3::Zero();   // local, m
  Quat rotation = Quat::Identity();  // local rest rotation
};

struct LimbDef {
  std::string limb;                        // "arm" / "leg"
  std::string mesh_name;                   // "arm_mesh" / "leg_mesh"
  std::array<JointDef, 3> joints;          // root, torque joint, end
  TubeSpec tube;                           // in the limb frame = the root joint's rest frame
  std::array<double, 2> blend_half_width;  // skin-weight blend at the torque joint and at the end joint, m
  // Where the end joint's blend is centred, relative to the end joint (m along the axis; 0 = at the
  // joint). The twist sample moves it up the forearm, so a wrist twist spreads over the forearm.
  double end_blend_offset = 0;
  MuscleParams muscle;
  double flex_min_deg = 0, flex_max_deg = 0;             // sampled flexion range of the torque joint
  double torque_min = 0, torque_max = 0;                 // N*m
  int rings = 0, segments = 0, angles = 0, torques = 0;  // defaults (the shipped samples)
  // An animation clip in rig.glb (empty name: none): the torque joint flexes 0 → peak → 0 over the
  // clip, φ(t) = peak · (1 − cos 2πt/T) / 2, keyed at kClipKeyRate (LINEAR); the other joints at rest,
  // the pose every training example holds them in. The arm's `curl_10kg` (samples/README.md).
  std::string clip_name;
  double clip_peak_deg = 0, clip_seconds = 0;
};
constexpr int kClipKeyRate = 30;  // keys per second of a sample clip

LimbDef limb_def(Limb which);
// Sets the muscle's side from the rig (the torque joint's local +Z, where the child bone folds to) and
// checks the chain is straight along +Y: the last step of every LimbDef.
void finish_limb_def(LimbDef& def);

// Local rotation of the torque joint at flexion φ (rad).
Quat flexed_rotation(const LimbDef& def, double flexion);
// Local rotation of the root (the torque joint's parent) turned ψ (rad) beyond rest: rest · Rx(ψ),
// about the same local axis as the flexion, so the whole limb swings towards the root's local +Z.
Quat parent_rotation(const LimbDef& def, double parent_angle);
// Local rotation of the end joint twisted ω (rad) about its bone: rest · Ry(ω) (the twist sample's
// pronation / supination; the arm and leg keep ω = 0).
Quat twisted_rotation(const LimbDef& def, double twist);
// World transforms of the three joints at flexion φ (rad) with the root turned ψ (rad, 0 = rest, as
// in every training example) and the end joint twisted ω (rad, 0 = rest).
std::array<Mat4, 3> joint_world(const LimbDef& def, double flexion, double parent_angle = 0.0, double twist = 0.0);

struct LimbRig {
  LimbDef def;
  LimbMesh mesh;                   // limb frame
  std::vector<Vec3> rest;          // world-space rest positions, rounded to float as rig.glb stores them
  std::vector<Vec3> rest_normals;  // area-weighted, welded across the seam
  std::array<Mat4, 3> rest_world;  // joints' world transforms at rest (inverse bind = their inverses)
};

LimbRig build_limb_rig(const LimbDef& def, int rings, int segments);

// Ground truth of one example, world space: the rest skin offset radially by the muscle model's
// Δ(u, ψ) at (φ, τ), then dual-quaternion skinned with the rig's weights, the root turned by
// `parent_angle` (rad) and the end joint twisted `twist` (rad). The muscle crosses only the torque
// joint, so the root's turn moves the limb rigidly about the root joint.
std::vector<Vec3> example_positions(const LimbRig& rig, double flexion, double torque, double parent_angle = 0.0, double twist = 0.0);

struct ExampleSpec {
  std::string file;  // relative to the output folder, e.g. "examples/007.glb"
  double flexion_deg = 0;
  double torque = 0;      // N*m
  double parent_deg = 0;  // the torque joint's parent turned this far beyond rest (heldout_parent only)
  double twist_deg = 0;   // the end joint twisted this far about its bone (twist sample only)
};

struct SamplePlan {
  std::vector<ExampleSpec> examples;  // angle-major: angles evenly over the range, torques evenly min..max
  std::vector<ExampleSpec> heldout;   // two per gap between training angles, torques off the training grid
};

// Throws tsk::Error unless angles ≥ 2, torques ≥ 2 and angles × torques ≤ 10000.
SamplePlan plan_samples(const LimbDef& def, int angles, int torques);

// The parent-joint held-out set (heldout_parent/NNN.glb): the training examples hold the parent at
// rest, so these turn it kParentTurnsDeg beyond (one sign: the sense of the flexion). Per turn, four
// examples at flexions at the middle of the range's quarters, each at another torque (¼, ¾, ½ and
// all of the range, rounded to 0.01 N·m); turn-major, so the first four are the +30° ones.
constexpr double kParentTurnsDeg[2] = {30.0, 60.0};
std::vector<ExampleSpec> plan_parent_heldout(const LimbDef& def);

// Writes rig.glb, every example of `plan` and `parent` (their folders created), then the manifests,
// and removes stale numbered files: the files of every limb-like sample (arm, leg, twist).
SynthResult write_limb_files(const LimbRig& rig, const SamplePlan& plan, const std::vector<ExampleSpec>& parent, const std::string& dir);

// Throws tsk::Error for an empty folder or negative sizes (0 = the sample's default).
void check_synth_options(const std::string& dir, const SynthOptions& o);

}  // namespace tsk::synth
