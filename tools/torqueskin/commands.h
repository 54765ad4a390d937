// The subcommands of the `torqueskin` CLI. main.cpp owns the argument parsing (CLI11 lives in that one
// translation unit); each cmd_*.cpp implements one run_* function as a thin shell over the library.
// Each returns the process exit code: 0 success, 1 problems found / bad input, 2 could not run.
#pragma once
#include <torqueskin/model.h>

#include <string>
#include <utility>
#include <vector>

namespace tsk::cli {

// The formulation a --formulation value names (main.cpp has already checked it is one; "auto" is
// resolved by choose_formulation before this is asked).
inline Formulation formulation_named(const std::string& name) {
  Formulation f = Formulation::LbsRelative;
  formulation_from_name(name, f);
  return f;
}

struct GlobalArgs {
  bool quiet = false;    // no progress on stderr
  bool verbose = false;  // per-stage timings on stderr
};

struct FitArgs {
  std::string manifest;
  std::string output;
  std::string fr_degree = "2";  // 1..3 or "auto"
  std::string fs_degree = "2";
  std::string formulation = "auto";  // or "lbs-relative", "rest", "rest-linear", "paper"
  double anchor_threshold = 0.003;
  int free_rings = 1;
  double ridge = 1e-2;
  int threads = 0;     // 0 = all cores
  bool draco = false;  // compress the skinned mesh with KHR_draco_mesh_compression (sequential, lossless)
};

struct PoseArgs {
  std::string model;
  std::string pose;       // a pose file; or, instead, `animation`
  std::string animation;  // a clip of the model (name or index), sampled at `time` or at each of `frames`
  std::string time;       // seconds (a checked finite number; empty: not given)
  std::string frames;     // A:B:STEP seconds: one output per frame into the folder `output`
  std::string torque;     // a number, or JOINT=VALUE,... (torque_option.h); empty: not given
  std::string output;
  std::string backend = "cpu";
  std::string node;  // the node carrying TSK_torque_skinning (name or index); empty: the only one
};

struct BenchArgs {
  std::string model;
  int frames = 200;
  int repetitions = 9;
  bool stages = false;  // also time each step of the evaluation
  std::string format = "text";
  std::string node;  // as PoseArgs::node
};

struct SynthArgs {
  std::string what;  // "arm" or "leg"
  std::string output_dir;
  int rings = 0;  // 0 = the shipped sample's resolution
  int segments = 0;
  int angles = 0;        // 0 = default
  int torques = 0;       // per angle, including min and max; 0 = default
  std::string from;      // --from RIG: examples for this rig instead of a sample limb
  std::string joint;     // --joint NAME|NODE_INDEX (with --from; empty = choose one)
  std::string mesh;      // --mesh NAME (with --from; the skinned mesh node)
  double max_angle = 0;  // --max-angle DEG (with --from; 0 = 90)
  std::string data;      // --data DIR (with makehuman: the MakeHuman_MPFB2 folder)
  bool body = false;     // --body (with makehuman: the whole-body, multi-channel sample)
  bool force = false;    // --force: write into a folder that already holds files
};

struct StatsArgs {
  std::string csv;
  std::string factors;  // "A,B" column names; empty = first two columns
  std::string value;    // column name; empty = last column
  std::string format = "text";
  double alpha = 0.05;
};

struct EvalArgs {
  std::string manifest;
  std::string heldout;                 // a second manifest of examples kept out of the fit
  std::string protocol = "in-sample";  // in-sample | loo | kfold=K | extrapolate-angle=K | leave-one-angle-out (not with --heldout)
  std::string format = "text";
  std::string unit = "vertex";  // vertex (errors averaged over the examples) | vertex-example
  std::string csv;              // raw errors of the nine cells, for `stats`
  std::string report_dir;       // Markdown report with tables, heat maps and the blend plot
  double alpha = 0.05;
  bool paired = false;  // paired per-vertex t-tests of every method against the best cell
  FitArgs fit;          // the torque model's options (degrees, formulation, ridge, ...)
};

// `torqueskin preview ...` runs the separate torqueskin-preview executable (it links Embree and
// OpenImageIO, which would slow every other command's start): `args` are passed through.
struct PreviewArgs {
  std::vector<std::string> args;
};

// `torqueskin lint FILE...`: exit 0 when no file has a problem at the --fail-on level, 1 when one has,
// 2 when a file cannot be read or an argument is wrong (see docs/lint-codes.md).
struct LintArgs {
  std::vector<std::string> files;
  std::string format = "text";                       // of stdout: "text" (one line per message) or "json" (the validator's report)
  std::string output;                                // also write the JSON report here
  int max_issues = 0;                                // per file; 0 = no limit
  std::vector<std::string> ignore, only, overrides;  // codes; overrides as CODE=SEVERITY
  std::string fail_on = "error";                     // or "warning"
  bool list_codes = false;                           // print the code table (Markdown) and exit
};

// `torqueskin inspect FILE`: what the loader sees (meshes, skins, joints, welding, influences, warnings).
struct InspectArgs {
  std::string file;
  std::string format = "text";  // or "json"
  std::string mesh;             // only this skinned mesh node
};

// `torqueskin reattach OPTIMIZED --model FITTED -o OUT`: the fitted model carried over to a copy of
// its asset that another tool rewrote (reordered, re-split, quantized, compressed) and that lost the
// extension.
struct ReattachArgs {
  std::string optimized;
  std::string model;
  std::string output;
  std::string node;        // the node of --model carrying TSK_torque_skinning (name or index); empty: the only one
  double tolerance = 0.0;  // world units; 0 = derived from the quantization
};

// `torqueskin torque MODEL --animation NAME --payload MASS@JOINT -o OUT`: the torque joint's torque
// over a clip by inverse dynamics, written as the clip's torque track (docs/dynamics.md).
struct TorqueArgs {
  std::string model;
  std::string animation;                                 // clip name or index
  std::vector<std::pair<double, std::string>> payloads;  // (kg, joint name or index), from --payload MASS@JOINT
  double density = 1060.0;                               // kg/m³ (muscle)
  std::string channel;                                   // the torque channel's joint; empty: the only one
  std::string node;                                      // the node carrying TSK_torque_skinning
  double rate = 30.0;                                    // frames per second the clip is sampled at
  std::string output;
};

int run_inspect(const GlobalArgs&, const InspectArgs&);
int run_torque(const GlobalArgs&, const TorqueArgs&);
int run_fit(const GlobalArgs&, const FitArgs&);
int run_eval(const GlobalArgs&, const EvalArgs&);
int run_pose(const GlobalArgs&, const PoseArgs&);
int run_bench(const GlobalArgs&, const BenchArgs&);
int run_synth(const GlobalArgs&, const SynthArgs&);
int run_stats(const GlobalArgs&, const StatsArgs&);
int run_preview(const GlobalArgs&, const PreviewArgs&);
int run_lint(const GlobalArgs&, const LintArgs&);
int run_reattach(const GlobalArgs&, const ReattachArgs&);

}  // namespace tsk::cli
