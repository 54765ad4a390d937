// `torqueskin synth --from RIG`: example sets for any skinned glTF. One joint J of the rig is flexed
// over a range; the project's muscle model (muscle_model.h, the arm's biceps parameters scaled to the
// bone) lies on J's parent bone P → J, on the side the child folds towards, and crosses J. Ground
// truth, as for the limb samples: the rest skin offset along its rest normal by Δ(u, ψ) at (φ, τ), then
// dual-quaternion skinned with the rig's own weights and the joints' rest-relative motions.
//
// Files: DIR/examples/NNN.glb, DIR/heldout/NNN.glb, DIR/manifest.json, DIR/heldout.json. The
// manifests reference the rig file itself (a path relative to DIR), never a copy. Each example keeps
// the rig's node hierarchy (names, or the same node indices when the rig is unnamed) with J posed, and
// one unskinned mesh on the rig's mesh node holding the example shape (glTF vertex order of the rig).
#pragma once
#include <torqueskin/types.h>

#include <string>
#include <vector>

namespace tsk::synth {

struct RigSynthOptions {
  std::string rig;        // .gltf / .glb with a skin
  std::string joint;      // node name or node index; empty = choose one
  std::string mesh;       // skinned mesh node name (or index); empty = the only one
  int angles = 0;         // sampled flexion angles, 0 = 6
  int torques = 0;        // torques per angle, min and max included, 0 = 5
  double max_angle_deg = 0;  // flexion range 0..max, 0 = 90°
};

struct RigSynthResult {
  std::string dir;
  std::string rig_reference;   // the manifest's "rig" (relative to dir)
  int mesh_node = -1;
  std::string mesh_label;
  int joint_node = -1, parent_node = -1;
  std::string joint_label, parent_label;
  bool joint_chosen = false;   // picked automatically
  std::string choice_reason;   // why this joint (when picked)
  Vec3 side = Vec3::Zero();    // world direction the muscle lies on and the child folds towards
  Vec3 axis = Vec3::Zero();    // world flexion axis (bone × side)
  std::string side_reason;
  double flex_max_deg = 0;
  bool range_reduced = false;  // the default 90° folded the skin over; the range was reduced
  size_t folded_triangles = 0; // welded triangles folded over at the largest flexion
  double bone_length = 0;      // |P → J| in the rig's units
  double max_offset = 0;       // largest muscle offset over the examples, rig units
  size_t muscle_vertices = 0;  // welded vertices the muscle moves at full activation
  bool footprint_stretched = false;  // too few vertices over the belly: its skin footprint spans the bone
  int vertices = 0, welded = 0, triangles = 0;
  int examples = 0, heldout = 0;
  std::vector<std::string> warnings;
};

// Writes the example set. Throws tsk::Error naming the file / the joint and what to do.
RigSynthResult write_rig_samples(const std::string& dir, const RigSynthOptions& options);

}  // namespace tsk::synth
