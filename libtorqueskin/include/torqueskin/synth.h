// Sample example sets (`torqueskin synth`): rigs and examples whose ground truth is the project's
// muscle model, written as the files `fit` and `eval` read (a manifest, the rig, examples/NNN.glb,
// heldout.json, heldout/NNN.glb; samples/README.md). Four sources (the fourth, the whole MakeHuman body, in section 4 below):
//
// 1. The sample limbs (arm, leg): their definitions, posing, and the files the fitter
// reads (rig.glb, examples/NNN.glb, manifest.json, heldout/NNN.glb, heldout.json). The file contract
// and the muscle model are documented in samples/README.md.
//
// Rig conventions: three joints in a chain, root → torque joint → end (shoulder → elbow → wrist,
// hip → knee → ankle). Every joint's bone runs along its local +Y; the child joints sit at (0, ℓ, 0) in
// their parent's frame and have rest rotations that twist about that +Y (non-identity, so fitters must
// use rest-relative rotations); the root joint's rest rotation orients the whole limb in the world.
// Flexion φ of the torque joint: local rotation = rest rotation · Rx(φ), which folds the child bone
// towards the torque joint's local +Z, the side the flexor muscle lies on.
//
// 2. `torqueskin synth --from RIG`: example sets for any skinned glTF. One joint J of the rig is flexed
//    over a range; the project's muscle model (muscle_model.h, the arm's biceps parameters scaled to the
//    bone) lies on J's parent bone P → J, on the side the child folds towards, and crosses J. Ground
//    truth, as for the limb samples: the rest skin offset along its rest normal by Δ(u, ψ) at (φ, τ), then
//    dual-quaternion skinned with the rig's own weights and the joints' rest-relative motions.
//
//    Files: DIR/examples/NNN.glb, DIR/heldout/NNN.glb, DIR/manifest.json, DIR/heldout.json. The
//    manifests reference the rig file itself (a path relative to DIR), never a copy. Each example keeps
//    the rig's node hierarchy (names, or the same node indices when the rig is unnamed) with J posed, and
//    one unskinned mesh on the rig's mesh node holding the example shape (glTF vertex order of the rig).
//
// 3. `torqueskin synth makehuman --data DIR -o OUT`: the MakeHuman body (MPFB2 data, CC0) as a skinned
//    glTF with its 53-bone game-engine rig, and example meshes over right-elbow flexion whose bulge is
//    the artist-authored upper-arm muscle target driven by torque through the muscle model
//    (samples/makehuman_arm/README.md has the derivation, the conventions and the file list).
//
//    DIR is the MakeHuman_MPFB2 folder: 3dobjs/base.obj, mesh_metadata/basemesh_vertex_groups.json,
//    rigs/standard/rig.game_engine.json + weights.game_engine.json, targets/arms/r-upperarm-muscle-incr.target.gz
//    (and LICENSE.md / NOTICE.md, copied next to the output for attribution).
//
// Outputs: files under the output folder (deterministic: the bytes depend only on the inputs and
// options) and a result struct describing what was written.
#pragma once
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tsk::synth {

// ---- 1. The sample limbs
enum class Limb { Arm, Leg };

// "arm" or "leg"; throws tsk::Error otherwise.
Limb parse_limb(const std::string& name);

struct SynthOptions {
  int rings = 0, segments = 0, angles = 0, torques = 0;  // 0 = the limb's default
};

struct SynthResult {
  std::string dir;
  int vertices = 0, triangles = 0;
  int examples = 0, heldout = 0;
  int heldout_parent = 0;  // heldout_parent/NNN.glb: the torque joint's parent turned beyond its training range
};

// Writes dir/rig.glb, dir/examples/NNN.glb, dir/manifest.json, dir/heldout/NNN.glb, dir/heldout.json,
// dir/heldout_parent/NNN.glb and dir/heldout_parent.json, heldout_parent_30.json, heldout_parent_60.json
// (the shoulder / hip turned 30° and 60° beyond rest, where every training example holds it; samples/README.md)
// (creating the folders). Stale NNN.glb files in examples/ and heldout/ from an earlier, larger run are
// removed. The bytes depend only on the arguments. Throws tsk::Error naming the path on I/O failure.
SynthResult write_limb_samples(Limb which, const std::string& dir, const SynthOptions& options);

// The twist sample (samples/README.md "The twist sample"): a forearm whose wrist twists up to ±85°
// about its bone while the elbow flexes under torque, with the same files as the limbs (the
// heldout_parent sets turn the upper_arm root). Default 160 rings × 64 segments (20,480 triangles).
SynthResult write_twist_samples(const std::string& dir, const SynthOptions& options);

// ---- 2. Examples for any skinned glTF

struct RigSynthOptions {
  std::string rig;           // .gltf / .glb with a skin
  std::string joint;         // node name or node index; empty = choose one
  std::string mesh;          // skinned mesh node name (or index); empty = the only one
  int angles = 0;            // sampled flexion angles, 0 = 6
  int torques = 0;           // torques per angle, min and max included, 0 = 5
  double max_angle_deg = 0;  // flexion range 0..max, 0 = 90°
};

struct RigSynthResult {
  std::string dir;
  std::string rig_reference;  // the manifest's "rig" (relative to dir)
  int mesh_node = -1;
  std::string mesh_label;
  int joint_node = -1, parent_node = -1;
  std::string joint_label, parent_label;
  bool joint_chosen = false;  // picked automatically
  std::string choice_reason;  // why this joint (when picked)
  Vec3 side = Vec3::Zero();   // world direction the muscle lies on and the child folds towards
  Vec3 axis = Vec3::Zero();   // world flexion axis (bone × side)
  std::string side_reason;
  double flex_max_deg = 0;
  bool range_reduced = false;        // the default 90° folded the skin over; the range was reduced
  size_t folded_triangles = 0;       // welded triangles folded over at the largest flexion
  double bone_length = 0;            // |P → J| in the rig's units
  double max_offset = 0;             // largest muscle offset over the examples, rig units
  size_t muscle_vertices = 0;        // welded vertices the muscle moves at full activation
  bool footprint_stretched = false;  // too few vertices over the belly: its skin footprint spans the bone
  int vertices = 0, welded = 0, triangles = 0;
  int examples = 0, heldout = 0;
  std::vector<std::string> warnings;
};

// Writes the example set. Throws tsk::Error naming the file / the joint and what to do.
RigSynthResult write_rig_samples(const std::string& dir, const RigSynthOptions& options);

// ---- 3. The MakeHuman body

struct MakehumanOptions {
  std::string data;  // the MakeHuman_MPFB2 folder
  int angles = 0;    // sampled flexion angles, 0 = 6 (0..120°)
  int torques = 0;   // torques per angle, min and max included, 0 = 5 (0..40 N·m)
};

struct MakehumanResult {
  std::string dir;
  int vertices = 0, triangles = 0, joints = 0;
  int max_influences = 0;        // per vertex, before the cap of 8
  int target_vertices = 0;       // body vertices the muscle target moves
  double target_max_offset = 0;  // m, the target at full strength
  double rest_flexion_deg = 0;   // angle between the upper- and lower-arm bones in the rest mesh
  double max_skin_change = 0;    // m, largest |example − rest| over all examples
  int examples = 0, heldout = 0;
  int heldout_parent = 0;           // heldout_parent/NNN.glb: upperarm_r turned beyond its training range
  std::vector<std::string> copied;  // licence files copied into dir
};

// Writes dir/rig.glb, dir/examples/NNN.glb, dir/heldout/NNN.glb, dir/manifest.json, dir/heldout.json,
// dir/heldout_parent/NNN.glb with heldout_parent.json, heldout_parent_30.json, heldout_parent_60.json
// (upperarm_r turned 30° / 60° beyond rest) and copies LICENSE.md / NOTICE.md. Deterministic: the bytes depend only on the inputs and options.
// Throws tsk::Error naming the file and what is wrong.
MakehumanResult write_makehuman_sample(const std::string& dir, const MakehumanOptions& options);

// ---- 4. The MakeHuman whole body (`synth makehuman --body`; samples/makehuman_body/README.md)
//
// The same body, rig and weights, with eight torque channels posed and loaded together in every
// example: shoulders (upperarm_l/_r), elbows (lowerarm_l/_r), knees (calf_l/_r) and ankles
// (foot_l/_r). Each channel drives the artist muscle targets of targets/arms and targets/legs that
// span its joint (the upper-arm-shoulder target the shoulder, the upper-arm and lower-arm targets the
// elbow, the upper-leg target the knee, the lower-leg target the ankle) through the muscle model of
// its limb (muscle_model.h: the arm's for shoulder and elbow, the leg's for knee and ankle). The
// examples' angles and torques are a decorrelated Latin hypercube (synth/channel_design.h). The
// manifests are multi-channel: "torques" lists the channels, each example's "torque" names a value
// for every one.

struct MakehumanBodyOptions {
  std::string data;  // the MakeHuman_MPFB2 folder
  int examples = 0;  // training examples, 0 = 60
  int heldout = 0;   // held-out examples, 0 = 20
};

struct MakehumanBodyTarget {
  std::string file;       // relative to the data folder
  int vertices = 0;       // body vertices it moves
  double max_offset = 0;  // m, at full strength
};

struct MakehumanBodyChannel {
  std::string joint;   // the torque joint: the bone whose head is the joint
  std::string motion;  // e.g. "elbow flexion"
  double angle_min_deg = 0, angle_max_deg = 0, rest_angle_deg = 0;
  double torque_min = 0, torque_max = 0;  // N*m
  std::vector<MakehumanBodyTarget> targets;
  int region_vertices = 0;  // body vertices any of its targets moves
};

struct MakehumanBodyOverlap {
  std::string a, b;  // two channels' joints
  int vertices = 0;  // body vertices both regions share
};

struct MakehumanBodyResult {
  std::string dir;
  int vertices = 0, triangles = 0, joints = 0, max_influences = 0;
  std::vector<MakehumanBodyChannel> channels;
  std::vector<MakehumanBodyOverlap> overlaps;  // the channel pairs whose regions share vertices
  double max_torque_correlation = 0;           // largest |corr| between two channels' torques, training examples
  double max_design_correlation = 0;           // the same over all angle and torque columns, training examples
  double max_heldout_torque_correlation = 0;   // the torques' largest |corr| over the held-out examples
  double max_skin_change = 0;                  // m, largest |example − rest| over all examples
  int examples = 0, heldout = 0;
  std::vector<std::string> copied;  // licence files copied into dir
};

// Writes dir/rig.glb, dir/examples/NNN.glb, dir/heldout/NNN.glb, dir/manifest.json, dir/heldout.json
// and copies LICENSE.md / NOTICE.md. Deterministic: the bytes depend only on the inputs and options.
// Throws tsk::Error naming the file and what is wrong.
MakehumanBodyResult write_makehuman_body_sample(const std::string& dir, const MakehumanBodyOptions& options);

}  // namespace tsk::synth
