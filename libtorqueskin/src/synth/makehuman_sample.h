// `torqueskin synth makehuman --data DIR -o OUT`: the MakeHuman body (MPFB2 data, CC0) as a skinned
// glTF with its 53-bone game-engine rig, and example meshes over right-elbow flexion whose bulge is
// the artist-authored upper-arm muscle target driven by torque through the muscle model
// (samples/makehuman_arm/README.md has the derivation, the conventions and the file list).
//
// DIR is the MakeHuman_MPFB2 folder: 3dobjs/base.obj, mesh_metadata/basemesh_vertex_groups.json,
// rigs/standard/rig.game_engine.json + weights.game_engine.json, targets/arms/r-upperarm-muscle-incr.target.gz
// (and LICENSE.md / NOTICE.md, copied next to the output for attribution).
#pragma once
#include <string>
#include <vector>

namespace tsk::synth {

struct MakehumanOptions {
  std::string data;  // the MakeHuman_MPFB2 folder
  int angles = 0;    // sampled flexion angles, 0 = 6 (0..120°)
  int torques = 0;   // torques per angle, min and max included, 0 = 5 (0..40 N·m)
};

struct MakehumanResult {
  std::string dir;
  int vertices = 0, triangles = 0, joints = 0;
  int max_influences = 0;          // per vertex, before the cap of 8
  int target_vertices = 0;         // body vertices the muscle target moves
  double target_max_offset = 0;    // m, the target at full strength
  double rest_flexion_deg = 0;     // angle between the upper- and lower-arm bones in the rest mesh
  double max_skin_change = 0;      // m, largest |example − rest| over all examples
  int examples = 0, heldout = 0;
  std::vector<std::string> copied;  // licence files copied into dir
};

// Writes dir/rig.glb, dir/examples/NNN.glb, dir/heldout/NNN.glb, dir/manifest.json, dir/heldout.json
// and copies LICENSE.md / NOTICE.md. Deterministic: the bytes depend only on the inputs and options.
// Throws tsk::Error naming the file and what is wrong.
MakehumanResult write_makehuman_sample(const std::string& dir, const MakehumanOptions& options);

}  // namespace tsk::synth
