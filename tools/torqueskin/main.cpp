// torqueskin: example meshes -> torque-integrated skinning in glTF. Argument parsing only; the work is
// in the library (see commands.h).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include <torqueskin/load_policy.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/pose.h>
#include <torqueskin/version.h>

#include "commands.h"
#include "torque_option.h"
#include "exit_status.h"

using namespace tsk::cli;

namespace {

// Every subcommand's arguments: filled in by the parser, read by the callback that runs the command.
struct CommandArgs {
  FitArgs fit;
  EvalArgs eval;
  PoseArgs pose;
  BenchArgs bench;
  SynthArgs synth;
  StatsArgs stats;
  LintArgs lint;
  InspectArgs inspect;
  PreviewArgs preview;
  ReattachArgs reattach;
  TorqueArgs torque;
};

// Numeric options are checked as text before CLI11 converts them: CLI::Range lets NaN through, and an
// empty value or 1e400 must be refused naming the option, not become 0 or inf.
const CLI::Validator kFiniteNumber(
    [](std::string& text) -> std::string {
      if (text.empty()) return "needs a number (got an empty value)";
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0') return "needs a number (got '" + text + "')";
      if (!std::isfinite(value))
        return "needs a finite number (got '" + text + "', which is " + (std::isnan(value) ? "not a number" : "out of range") + ")";
      return {};
    },
    "NUMBER");

// Output paths are checked before any work (a wrong extension after a whole fit wastes it).
CLI::Validator output_path_check(std::vector<std::string> extensions) {
  return CLI::Validator(
      [extensions](std::string& path) -> std::string {
        try {
          tsk::check_output_path(path, "", extensions);
        } catch (const tsk::Error& e) {
          return e.what();
        }
        return {};
      },
      "PATH");
}
const CLI::Validator kGltfOutput = output_path_check({".glb", ".gltf"});
const CLI::Validator kAnyOutput = output_path_check({});
const CLI::Validator kNonEmpty([](std::string& text) -> std::string { return text.empty() ? "needs a value (got an empty one)" : ""; },
                               "TEXT");

// --missing-joints on the commands that read poses or examples: refused by default (a file lacking a
// skin joint would silently be taken at rest), or accepted at rest with a warning.
void add_missing_joints_option(CLI::App& command) {
  command
      .add_option_function<std::string>(
          "--missing-joints",
          [](const std::string& policy) {
            tsk::set_missing_joints(policy == "rest" ? tsk::MissingJoints::rest : tsk::MissingJoints::refuse);
          },
          "A pose or example file lacking some of the rig's skin joints (by node name): refuse (default) or rest (keep those "
          "joints at their rest transform, with a warning)")
      ->check(CLI::IsMember({"refuse", "rest"}));
}

// `fit`: manifest → fitted asset.
void add_fit_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  FitArgs& fit = args.fit;
  auto* fit_cmd = app.add_subcommand("fit", "Fit a TSK_torque_skinning model from example meshes (see README: manifest format)");
  fit_cmd->add_option("manifest", fit.manifest, "Manifest JSON listing the rig and the examples")->required()->check(CLI::ExistingFile);
  fit_cmd->add_option("-o,--output", fit.output, "Output asset: .glb or .gltf (the rig plus the extension)")
      ->required()
      ->check(kGltfOutput);
  fit_cmd
      ->add_option("--fr-degree", fit.fr_degree,
                   "Degree of the rotation blend polynomial f_r: 1, 2, 3 or auto (chosen as `eval` recommends, in-sample)")
      ->check(CLI::IsMember({"1", "2", "3", "auto"}));
  fit_cmd
      ->add_option("--fs-degree", fit.fs_degree,
                   "Degree of the scale/shear blend polynomial f_s: 1, 2, 3 or auto (chosen as `eval` recommends, in-sample)")
      ->check(CLI::IsMember({"1", "2", "3", "auto"}));
  fit_cmd
      ->add_option("--formulation", fit.formulation,
                   "auto (default: lbs-relative, rest or rest-linear, whichever leave-one-angle-out cross-validation on the examples "
                   "favours), lbs-relative (gradients regressed relative to the LBS gradient), "
                   "rest (gradients of the un-skinned shapes, solved in rest space and skinned), "
                   "rest-linear (as rest, the gradients split and blended linearly) "
                   "or paper (absolute gradients, the paper as written)")
      ->check(CLI::IsMember({"auto", "lbs-relative", "rest", "rest-linear", "paper"}));
  fit_cmd
      ->add_option("--anchor-threshold", fit.anchor_threshold,
                   "Vertices whose LBS error is below this fraction of the largest are anchored to LBS")
      ->check(kFiniteNumber)
      ->check(CLI::Range(0.0, 1.0));
  fit_cmd
      ->add_option("--free-rings", fit.free_rings,
                   "Rings of neighbours freed around the high-error vertices (0 is faster per frame, 1 is more accurate)")
      ->check(CLI::Range(0, 8));
  fit_cmd->add_option("--ridge", fit.ridge, "Relative ridge regularisation of the predictors")
      ->check(kFiniteNumber)
      ->check(CLI::Range(0.0, 1e3));
  fit_cmd->add_option("-j,--threads", fit.threads, "Threads for the per-triangle work (0 = all cores)")->check(CLI::Range(0, 1024));
  fit_cmd->add_flag(
      "--draco", fit.draco,
      "Compress the skinned mesh with KHR_draco_mesh_compression (Draco's sequential encoder keeps the vertex order; lossless; "
      "marks the extension required; refused for meshes with morph targets)");
  add_missing_joints_option(*fit_cmd);
  fit_cmd->callback([&] { rc = run_fit(global, fit); });
}

// `eval`: the degree study and baselines on examples or held-out ones.
void add_eval_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  EvalArgs& eval = args.eval;
  auto* eval_cmd = app.add_subcommand("eval",
                                      "The paper's nine (deg f_r, deg f_s) cells with two-way ANOVA and Scheffe tests, beside LBS, the "
                                      "torque-blind predictor and pose-space correctives; recommends degrees");
  eval_cmd->add_option("manifest", eval.manifest, "Manifest of the examples to fit on")->required()->check(CLI::ExistingFile);
  eval_cmd->add_option("--heldout", eval.heldout, "Manifest of held-out examples to measure on (same rig)")->check(CLI::ExistingFile);
  eval_cmd->add_option("--protocol", eval.protocol,
                       "in-sample, loo, kfold=K, extrapolate-angle=K (hold out the K largest torque-joint angles) or "
                       "leave-one-angle-out (without --heldout)");
  eval_cmd->add_option("--format", eval.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  eval_cmd
      ->add_option("--unit", eval.unit,
                   "ANOVA unit: vertex (each vertex's error averaged over the examples, the paper's n) or vertex-example")
      ->check(CLI::IsMember({"vertex", "vertex-example"}));
  eval_cmd->add_option("--csv", eval.csv, "Write the nine cells' raw errors (fr_degree,fs_degree,example,vertex,sq_error) for `stats`")
      ->check(kAnyOutput);
  eval_cmd->add_option("--report", eval.report_dir, "Write a Markdown report with tables, heat maps and the blend plot into this folder")
      ->check(kNonEmpty);
  eval_cmd->add_option("--alpha", eval.alpha, "Significance level of the ANOVA, Scheffe tests and the recommendation")
      ->check(kFiniteNumber)
      ->check(CLI::Range(1e-12, 0.5));
  eval_cmd->add_flag("--paired", eval.paired,
                     "Also test every cell and baseline against the best cell with paired t-tests on the ANOVA's units (Holm-adjusted)");
  eval_cmd->add_option("--fr-degree", eval.fit.fr_degree, "Degree of f_r: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  eval_cmd->add_option("--fs-degree", eval.fit.fs_degree, "Degree of f_s: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  eval_cmd
      ->add_option("--formulation", eval.fit.formulation,
                   "As for fit: auto (chosen on the training manifest's examples), lbs-relative, rest, rest-linear or paper")
      ->check(CLI::IsMember({"auto", "lbs-relative", "rest", "rest-linear", "paper"}));
  eval_cmd->add_option("--anchor-threshold", eval.fit.anchor_threshold, "As for fit")->check(kFiniteNumber)->check(CLI::Range(0.0, 1.0));
  eval_cmd->add_option("--free-rings", eval.fit.free_rings, "As for fit")->check(CLI::Range(0, 8));
  eval_cmd->add_option("--ridge", eval.fit.ridge, "As for fit")->check(kFiniteNumber)->check(CLI::Range(0.0, 1e3));
  eval_cmd->add_option("-j,--threads", eval.fit.threads, "As for fit")->check(CLI::Range(0, 1024));
  add_missing_joints_option(*eval_cmd);
  eval_cmd->callback([&] { rc = run_eval(global, eval); });
}

// `pose`: a fitted asset at one pose and torque.
void add_pose_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  PoseArgs& pose = args.pose;
  auto* pose_cmd = app.add_subcommand("pose", "Evaluate a fitted asset at a pose and a torque");
  pose_cmd->add_option("model", pose.model, "Fitted asset (.glb/.gltf with TSK_torque_skinning)")->required()->check(CLI::ExistingFile);
  pose_cmd->add_option("--pose", pose.pose, "glTF whose nodes give the joints' local transforms, matched by name")
      ->check(CLI::ExistingFile);
  pose_cmd->add_option("--animation", pose.animation,
                       "Instead of --pose: a clip of the model (name or index) whose joint and torque channels are sampled at --time "
                       "or at each of --frames");
  pose_cmd->add_option("--time", pose.time, "With --animation: the time in seconds (clamped to the clip's range)")->check(kFiniteNumber);
  pose_cmd->add_option("--frames", pose.frames,
                       "With --animation: A:B:STEP seconds; writes OUT_DIR/frame_0000.glb, ... (at most 100000 frames)");
  pose_cmd
      ->add_option("--torque", pose.torque,
                   "Torque on the model's torque joint, in the manifest's unit; for several channels JOINT=VALUE,JOINT=VALUE. "
                   "Overrides the clip; a channel neither given nor animated takes its value, else its minimum")
      ->check(CLI::Validator([](std::string& text) { return tsk::cli::check_torque_option(text); }, "TORQUE"));
  pose_cmd
      ->add_option("-o,--output", pose.output, "Posed mesh as .glb/.gltf (static mesh, world space, with normals); with --frames a folder")
      ->required();
  pose_cmd->add_option("--node", pose.node, "The node carrying TSK_torque_skinning, by name or index (needed when several do)");
  pose_cmd->add_option("--backend", pose.backend, "cpu (reference), vulkan or gl (the GLSL runtime; lavapipe / llvmpipe without a GPU)")
      ->check(CLI::IsMember({"cpu", "vulkan", "gl"}));
  add_missing_joints_option(*pose_cmd);
  pose_cmd->callback([&] { rc = run_pose(global, pose); });
}

// `reattach`: a fitted model carried over to an optimized copy of its asset.
void add_reattach_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  ReattachArgs& r = args.reattach;
  auto* cmd = app.add_subcommand("reattach",
                                 "Carry a fitted model over to a copy of its asset that another tool optimized (gltfpack, glTF-Transform, "
                                 "Blender) and that lost TSK_torque_skinning; matches vertices by position, joints by name");
  cmd->add_option("optimized", r.optimized, "The rewritten asset (.glb/.gltf; quantized or Draco-compressed is fine)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", r.model, "The fitted asset the optimized one was made from (carries TSK_torque_skinning)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", r.output, "The optimized asset with the extension, as .glb/.gltf")->required()->check(kGltfOutput);
  cmd->add_option("--node", r.node, "The node of --model carrying TSK_torque_skinning, by name or index (needed when several do)");
  cmd->add_option("--tolerance", r.tolerance,
                  "Match distance in the skinned (world) space; default: half a quantization step through the joint matrices, plus "
                  "1e-5 x the bounding-box diagonal")
      ->check(kFiniteNumber)
      ->check(CLI::Range(0.0, 1e30));
  cmd->callback([&] { rc = run_reattach(global, r); });
}

// `--payload MASS@JOINT`: a positive finite mass in kg, then the joint (name or node index).
std::string parse_payload(const std::string& text, std::pair<double, std::string>& out) {
  const size_t at = text.find('@');
  if (at == std::string::npos || at == 0 || at + 1 == text.size()) return "needs MASS@JOINT, e.g. 10@wrist (got '" + text + "')";
  const std::string mass = text.substr(0, at);
  char* end = nullptr;
  const double value = std::strtod(mass.c_str(), &end);
  if (end == mass.c_str() || *end != '\0' || !std::isfinite(value) || !(value > 0.0))
    return "needs a positive finite mass in kg before '@' (got '" + mass + "')";
  out = {value, text.substr(at + 1)};
  return {};
}

// `torque`: inverse dynamics of a clip, written as its torque track.
void add_torque_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  TorqueArgs& t = args.torque;
  auto* cmd = app.add_subcommand("torque",
                                 "Compute the torque joint's torque over an animation clip by inverse dynamics (segment masses from the "
                                 "skinned mesh, gravity along -Y, a held payload) and write it as the clip's torque track");
  cmd->add_option("model", t.model, "Fitted asset (.glb/.gltf with TSK_torque_skinning) with the clip")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--animation", t.animation, "The clip, by name or index")->required()->check(kNonEmpty);
  cmd->add_option_function<std::vector<std::string>>(
         "--payload",
         [&t](const std::vector<std::string>& items) {
           t.payloads.clear();
           for (const auto& item : items) {
             std::pair<double, std::string> p;
             parse_payload(item, p);
             t.payloads.push_back(p);
           }
         },
         "A held mass, MASS@JOINT (kg at a joint of the chain the torque joint drives, by name or node index); repeat for several")
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& text) {
            std::pair<double, std::string> p;
            return parse_payload(text, p);
          },
          "MASS@JOINT"));
  cmd->add_option("--density", t.density, "Density of every segment, kg/m^3 (default 1060, muscle)")
      ->check(kFiniteNumber)
      ->check(CLI::Range(1e-12, 1e9));
  cmd->add_option("--channel", t.channel, "The torque channel, by its joint's name or index (needed when the model has several)");
  cmd->add_option("--node", t.node, "The node carrying TSK_torque_skinning, by name or index (needed when several do)");
  cmd->add_option("--rate", t.rate, "Frames per second the clip is sampled at (and keyed at in the track)")
      ->check(kFiniteNumber)
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("-o,--output", t.output, "Output asset .glb/.gltf: the input with the clip's torque track")
      ->required()
      ->check(kGltfOutput);
  cmd->callback([&] { rc = run_torque(global, t); });
}

// `bench`: per-frame evaluation time against LBS.
void add_bench_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  BenchArgs& bench = args.bench;
  auto* bench_cmd = app.add_subcommand("bench", "Per-frame CPU evaluation time against linear blend skinning, one thread");
  bench_cmd->add_option("model", bench.model, "Fitted asset")->required()->check(CLI::ExistingFile);
  bench_cmd->add_option("--frames", bench.frames, "Frames per measurement")->check(CLI::Range(1, 1000000));
  bench_cmd->add_option("--repetitions", bench.repetitions, "Alternating repetitions of each; the best counts")
      ->check(CLI::Range(1, 10000));
  bench_cmd->add_flag("--stages", bench.stages,
                      "Also time each step of the evaluation (best repetition per step), in ms and in LBS frames");
  bench_cmd->add_option("--format", bench.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  bench_cmd->add_option("--node", bench.node, "The node carrying TSK_torque_skinning, by name or index (needed when several do)");
  bench_cmd->callback([&] { rc = run_bench(global, bench); });
}

// `synth`: sample limbs, MakeHuman or examples for any rig.
void add_synth_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  SynthArgs& synth = args.synth;
  auto* synth_cmd = app.add_subcommand("synth", "Generate a sample limb (rig, examples from a muscle model, manifest)");
  synth_cmd->add_option("limb", synth.what, "arm, leg, twist (a twisting forearm) or makehuman (with --data), or give --from RIG")
      ->check(CLI::IsMember({"arm", "leg", "twist", "makehuman"}));
  synth_cmd->add_option("--data", synth.data, "With makehuman: the MakeHuman_MPFB2 data folder (base.obj, rig, weights, targets)")
      ->check(CLI::ExistingDirectory);
  synth_cmd->add_option("--from", synth.from, "Make examples for this skinned glTF/GLB instead of a sample limb")->check(CLI::ExistingFile);
  synth_cmd->add_option("--joint", synth.joint, "With --from: the joint to flex, node name or index (default: a mid-chain joint)");
  synth_cmd->add_option("--mesh", synth.mesh, "With --from: the skinned mesh node (when the rig has several)");
  synth_cmd->add_option("--max-angle", synth.max_angle, "With --from: flexion range 0..DEG (default 90)")
      ->check(kFiniteNumber)
      ->check(CLI::Range(0.0, 180.0));
  synth_cmd->add_option("-o,--output", synth.output_dir, "Output folder (created; refused when it holds files, unless --force)")
      ->required()
      ->check(kNonEmpty);
  synth_cmd->add_flag("--body", synth.body, "With makehuman: the whole body, shoulders, elbows, knees and ankles under torque together");
  synth_cmd->add_flag("--force", synth.force, "Write into an output folder that already holds files (replacing a sample's files there)");
  synth_cmd->add_option("--rings", synth.rings, "Rings along the limb (0 = the shipped sample's)")->check(CLI::Range(0, 100000));
  synth_cmd->add_option("--segments", synth.segments, "Vertices around the limb (0 = the shipped sample's)")->check(CLI::Range(0, 100000));
  synth_cmd->add_option("--angles", synth.angles, "Sampled joint angles (0 = default)")->check(CLI::Range(0, 1000));
  synth_cmd->add_option("--torques", synth.torques, "Torques per angle, min and max included (0 = default)")->check(CLI::Range(0, 1000));
  synth_cmd->callback([&] { rc = run_synth(global, synth); });
}

// `stats`: two-way ANOVA on a CSV.
void add_stats_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  StatsArgs& stats = args.stats;
  auto* stats_cmd = app.add_subcommand("stats", "Two-way ANOVA with interaction and Scheffe post hoc tests on a CSV of samples");
  stats_cmd->add_option("csv", stats.csv, "CSV with a header row")->required()->check(CLI::ExistingFile);
  stats_cmd->add_option("--factors", stats.factors, "The two factor columns, A,B (default: the first two)");
  stats_cmd->add_option("--value", stats.value, "The value column (default: the last)");
  stats_cmd->add_option("--format", stats.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  stats_cmd->add_option("--alpha", stats.alpha, "Significance level")->check(kFiniteNumber)->check(CLI::Range(1e-12, 0.5));
  stats_cmd->callback([&] { rc = run_stats(global, stats); });
}

// `lint`: the checks of fitted assets.
void add_lint_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  LintArgs& lint = args.lint;
  auto* lint_cmd =
      app.add_subcommand("lint",
                         "Check fitted assets: GLB container, JSON, accessors, skin, TSK_torque_skinning against its schema, "
                         "its factor and a smoke evaluation (Khronos glTF-Validator report format; codes in docs/lint-codes.md)");
  lint_cmd->add_option("files", lint.files, "Assets to check (.gltf or .glb)");
  lint_cmd
      ->add_option("--format", lint.format,
                   "Standard output: text (one line per message) or json (the validator's report; an array for several files)")
      ->check(CLI::IsMember({"text", "json"}));
  lint_cmd->add_option("-o,--output", lint.output, "Also write the JSON report to this file")->check(kAnyOutput);
  lint_cmd->add_option("--max-issues", lint.max_issues, "Report at most N messages per file (0 = all)")->check(CLI::Range(0, 1000000000));
  lint_cmd->add_option("--ignore", lint.ignore, "Codes to leave out, comma-separated")->delimiter(',')->allow_extra_args(false);
  lint_cmd->add_option("--only", lint.only, "Report only these codes, comma-separated")->delimiter(',')->allow_extra_args(false);
  lint_cmd->add_option("--override", lint.overrides, "Severity overrides CODE=error|warning|info|hint, comma-separated")
      ->delimiter(',')
      ->allow_extra_args(false);
  lint_cmd->add_option("--fail-on", lint.fail_on, "Exit 1 on errors (default) or on warnings too")
      ->check(CLI::IsMember({"error", "warning"}));
  lint_cmd->add_flag("--list-codes", lint.list_codes, "Print every code with its severity, meaning and fix (Markdown) and exit");
  lint_cmd->footer("Exit status: 0 no problem at the --fail-on level, 1 problems found, 2 could not run (unreadable file, bad arguments).");
  lint_cmd->callback([&] { rc = run_lint(global, lint); });
}

// `inspect`: what the loader sees in a glTF.
void add_inspect_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  InspectArgs& inspect = args.inspect;
  auto* inspect_cmd = app.add_subcommand(
      "inspect", "What the loader sees in a glTF: meshes, skins, joints, vertices before/after welding, influences, warnings");
  inspect_cmd->add_option("file", inspect.file, "Asset (.gltf or .glb)")->required()->check(CLI::ExistingFile);
  inspect_cmd->add_option("--format", inspect.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  inspect_cmd->add_option("--mesh", inspect.mesh, "Only this skinned mesh node (name or index)");
  inspect_cmd->callback([&] { rc = run_inspect(global, inspect); });
}

// `preview`: hands its arguments to torqueskin-preview.
void add_preview_command(CLI::App& app, const GlobalArgs& global, CommandArgs& args, int& rc) {
  PreviewArgs& preview = args.preview;
  auto* preview_cmd = app.add_subcommand(
      "preview", "Shaded renders of a fitted asset at several torques, or an error heat map (runs torqueskin-preview; see its --help)");
  preview_cmd->prefix_command();  // everything after `preview` goes to torqueskin-preview unparsed
  preview_cmd->fallthrough(false);
  preview_cmd->set_help_flag();
  preview_cmd->callback([&, preview_cmd] {  // preview_cmd by value: this function returns before the parse
    preview.args = preview_cmd->remaining();
    rc = run_preview(global, preview);
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torqueskin: fit, evaluate and validate torque-integrated skinning (TSK_torque_skinning) in glTF"};
  app.require_subcommand(1);
  app.fallthrough();  // -q / -v are accepted after the subcommand too
  app.set_version_flag("--version", std::string("torqueskin ") + tsk::kVersion);
  GlobalArgs global;
  app.add_flag("-q,--quiet", global.quiet, "No progress output on stderr");
  app.add_flag("-v,--verbose", global.verbose, "Print each stage's time on stderr");
  app.add_flag_function(
      "--allow-external-uris", [](std::int64_t) { tsk::set_allow_external_uris(true); },
      "Let glTF buffer URIs leave the asset's folder (absolute paths, .., symlinks out); for trusted input only");
  int rc = 0;
  tsk::install_temp_file_cleanup();  // Ctrl-C or kill leaves no OUT.tmp.* behind

  CommandArgs args;
  for (auto* add_command : {add_fit_command, add_eval_command, add_pose_command, add_bench_command, add_synth_command, add_stats_command,
                            add_lint_command, add_inspect_command, add_preview_command, add_reattach_command, add_torque_command})
    add_command(app, global, args, rc);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const tsk::Error& e) {
    return report_failure(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", describe_unexpected(e).c_str());
    return 2;
  }
  return rc;
}
