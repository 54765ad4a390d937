// torqueskin: example meshes -> torque-integrated skinning in glTF. Argument parsing only; the work is
// in the library (see commands.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.h"

using namespace tsk::cli;

int main(int argc, char** argv) {
  CLI::App app{"torqueskin: fit, evaluate and validate torque-integrated skinning (TSK_torque_skinning) in glTF"};
  app.require_subcommand(1);
  app.fallthrough();  // -q / -v are accepted after the subcommand too
  app.set_version_flag("--version", "torqueskin 0.1.0");
  GlobalArgs global;
  app.add_flag("-q,--quiet", global.quiet, "No progress output on stderr");
  app.add_flag("-v,--verbose", global.verbose, "Print each stage's time on stderr");
  int rc = 0;

  FitArgs fit;
  auto* fit_cmd = app.add_subcommand("fit", "Fit a TSK_torque_skinning model from example meshes (see README: manifest format)");
  fit_cmd->add_option("manifest", fit.manifest, "Manifest JSON listing the rig and the examples")->required()->check(CLI::ExistingFile);
  fit_cmd->add_option("-o,--output", fit.output, "Output asset: .glb or .gltf (the rig plus the extension)")->required();
  fit_cmd->add_option("--fr-degree", fit.fr_degree, "Degree of the rotation blend polynomial f_r: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  fit_cmd->add_option("--fs-degree", fit.fs_degree, "Degree of the scale/shear blend polynomial f_s: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  fit_cmd->add_option("--formulation", fit.formulation,
                      "lbs-relative (default: gradients regressed relative to the LBS gradient, LBS-error anchors) "
                      "or paper (absolute gradients, the paper as written)")
      ->check(CLI::IsMember({"lbs-relative", "paper"}));
  fit_cmd->add_option("--anchor-threshold", fit.anchor_threshold,
                      "Vertices whose LBS error is below this fraction of the largest are anchored to LBS")
      ->check(CLI::Range(0.0, 1.0));
  fit_cmd->add_option("--ridge", fit.ridge, "Relative ridge regularisation of the predictors")->check(CLI::Range(0.0, 1e3));
  fit_cmd->add_option("-j,--threads", fit.threads, "Threads for the per-triangle work (0 = all cores)")->check(CLI::Range(0, 1024));
  fit_cmd->callback([&] { rc = run_fit(global, fit); });

  EvalArgs eval;
  auto* eval_cmd = app.add_subcommand("eval", "Accuracy of the torque model against LBS, the torque-blind predictor, pose-space correctives and the paper's formulation");
  eval_cmd->add_option("manifest", eval.manifest, "Manifest of the examples to fit on")->required()->check(CLI::ExistingFile);
  eval_cmd->add_option("--heldout", eval.heldout, "Manifest of held-out examples to measure on (same rig)")->check(CLI::ExistingFile);
  eval_cmd->add_option("--protocol", eval.protocol, "in-sample, loo or kfold=K (without --heldout)");
  eval_cmd->add_option("--format", eval.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  eval_cmd->add_option("--fr-degree", eval.fit.fr_degree, "Degree of f_r: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  eval_cmd->add_option("--fs-degree", eval.fit.fs_degree, "Degree of f_s: 1, 2, 3")->check(CLI::IsMember({"1", "2", "3"}));
  eval_cmd->add_option("--anchor-threshold", eval.fit.anchor_threshold, "As for fit")->check(CLI::Range(0.0, 1.0));
  eval_cmd->add_option("--ridge", eval.fit.ridge, "As for fit")->check(CLI::Range(0.0, 1e3));
  eval_cmd->add_option("-j,--threads", eval.fit.threads, "As for fit")->check(CLI::Range(0, 1024));
  eval_cmd->callback([&] { rc = run_eval(global, eval); });

  PoseArgs pose;
  auto* pose_cmd = app.add_subcommand("pose", "Evaluate a fitted asset at a pose and a torque");
  pose_cmd->add_option("model", pose.model, "Fitted asset (.glb/.gltf with TSK_torque_skinning)")->required()->check(CLI::ExistingFile);
  pose_cmd->add_option("--pose", pose.pose, "glTF whose nodes give the joints' local transforms, matched by name")->required()->check(CLI::ExistingFile);
  pose_cmd->add_option("--torque", pose.torque, "Torque on the model's torque joint, in the manifest's unit")->required();
  pose_cmd->add_option("-o,--output", pose.output, "Posed mesh as .glb/.gltf (static mesh, world space, with normals)")->required();
  pose_cmd->add_option("--backend", pose.backend, "cpu (reference), vulkan or gl (the GLSL runtime; lavapipe / llvmpipe without a GPU)")->check(CLI::IsMember({"cpu", "vulkan", "gl"}));
  pose_cmd->callback([&] { rc = run_pose(global, pose); });

  BenchArgs bench;
  auto* bench_cmd = app.add_subcommand("bench", "Per-frame CPU evaluation time against linear blend skinning, one thread");
  bench_cmd->add_option("model", bench.model, "Fitted asset")->required()->check(CLI::ExistingFile);
  bench_cmd->add_option("--frames", bench.frames, "Frames per measurement")->check(CLI::Range(1, 1000000));
  bench_cmd->add_option("--format", bench.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  bench_cmd->callback([&] { rc = run_bench(global, bench); });

  SynthArgs synth;
  auto* synth_cmd = app.add_subcommand("synth", "Generate a sample limb (rig, examples from a muscle model, manifest)");
  synth_cmd->add_option("limb", synth.what, "arm or leg")->required()->check(CLI::IsMember({"arm", "leg"}));
  synth_cmd->add_option("-o,--output", synth.output_dir, "Output folder (created)")->required();
  synth_cmd->add_option("--rings", synth.rings, "Rings along the limb (0 = the shipped sample's)")->check(CLI::Range(0, 100000));
  synth_cmd->add_option("--segments", synth.segments, "Vertices around the limb (0 = the shipped sample's)")->check(CLI::Range(0, 100000));
  synth_cmd->add_option("--angles", synth.angles, "Sampled joint angles (0 = default)")->check(CLI::Range(0, 1000));
  synth_cmd->add_option("--torques", synth.torques, "Torques per angle, min and max included (0 = default)")->check(CLI::Range(0, 1000));
  synth_cmd->callback([&] { rc = run_synth(global, synth); });

  StatsArgs stats;
  auto* stats_cmd = app.add_subcommand("stats", "Two-way ANOVA with interaction and Scheffe post hoc tests on a CSV of samples");
  stats_cmd->add_option("csv", stats.csv, "CSV with a header row")->required()->check(CLI::ExistingFile);
  stats_cmd->add_option("--factors", stats.factors, "The two factor columns, A,B (default: the first two)");
  stats_cmd->add_option("--value", stats.value, "The value column (default: the last)");
  stats_cmd->add_option("--format", stats.format, "text or json")->check(CLI::IsMember({"text", "json"}));
  stats_cmd->add_option("--alpha", stats.alpha, "Significance level")->check(CLI::Range(1e-12, 0.5));
  stats_cmd->callback([&] { rc = run_stats(global, stats); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return rc;
}
