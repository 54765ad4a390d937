// `torqueskin fit MANIFEST -o OUT`: examples → TSK_torque_skinning asset (the rig, kept as it was, plus
// the extension).
#include <torqueskin/eval.h>
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/output_safety.h>

#include <chrono>

#include "commands.h"
#include "exit_status.h"
#include "formulation_option.h"
#include "log.h"

namespace tsk::cli {

int run_fit(const GlobalArgs& global, const FitArgs& args) {
  try {
    const auto t0 = std::chrono::steady_clock::now();
    ExampleSet set = load_example_set(args.manifest);
    for (const auto& w : set.warnings) warn(w);
    check_output_against_inputs(args.output);  // every file the load read, buffers and images included
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    FitOptions opt;
    // "auto": fit once at degree 2, then pick the degrees by eval's rule (in-sample) without refitting.
    const bool auto_fr = args.fr_degree == "auto", auto_fs = args.fs_degree == "auto";
    opt.fr_degree = auto_fr ? 2 : std::stoi(args.fr_degree);
    opt.fs_degree = auto_fs ? 2 : std::stoi(args.fs_degree);
    opt.anchor_threshold = args.anchor_threshold;
    opt.free_rings = args.free_rings;
    opt.ridge = args.ridge;
    opt.threads = args.threads;
    const bool show_progress = !global.quiet && stderr_is_terminal();
    opt.progress = [&](const char* stage, double fraction) {
      if (show_progress)
        std::fprintf(stderr, "\r%-14s %3.0f%%  %6.2f s", stage, 100.0 * fraction,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    };
    opt.formulation = resolve_formulation(global, set, opt, args.formulation);
    FitReport report;
    TorqueModel model = fit_model(set, opt, &report);
    for (const std::string& w : report.warnings) warn(w);
    if (show_progress) std::fprintf(stderr, "\n");
    if ((auto_fr || auto_fs) && set.several_channels()) {
      // Per channel, as `eval` decides per channel: its nine cells with the others at degree 2.
      const std::vector<DegreeRecommendation> r =
          choose_channel_degrees_in_sample(set, model, report, 0.05, auto_fr ? 0 : opt.fr_degree, auto_fs ? 0 : opt.fs_degree, opt.threads);
      for (size_t k = 0; k < r.size(); ++k) {
        model = with_channel_blend_degrees(model, report, {k}, r[k].fr, r[k].fs);
        log_line(global, "auto degrees of channel '" + set.channels[k].name + "' (eval's rule, in-sample, alpha 0.05): f_r " +
                             std::to_string(r[k].fr) + ", f_s " + std::to_string(r[k].fs) + " (best cell: f_r " +
                             std::to_string(r[k].best_fr) + ", f_s " + std::to_string(r[k].best_fs) + ")");
      }
    } else if (auto_fr || auto_fs) {
      const DegreeRecommendation r =
          choose_degrees_in_sample(set, model, report, 0.05, auto_fr ? 0 : opt.fr_degree, auto_fs ? 0 : opt.fs_degree, opt.threads);
      model = with_blend_degrees(model, report, r.fr, r.fs);
      log_line(global, "auto degrees (eval's rule, in-sample, alpha 0.05): f_r " + std::to_string(r.fr) + ", f_s " + std::to_string(r.fs) +
                           " (best cell: f_r " + std::to_string(r.best_fr) + ", f_s " + std::to_string(r.best_fs) + ")");
    }

    const auto tw = std::chrono::steady_clock::now();
    FittedAssetWriteOptions write_options;
    write_options.draco = args.draco;
    const FittedAssetWriteSummary d = write_fitted_asset(set.manifest.rig, model, args.output, write_options);
    if (args.draco)
      log_line(global, "draco: " + std::to_string(d.draco_primitives) + " primitive(s) compressed, binary " +
                           std::to_string(d.bin_bytes_before) + " -> " + std::to_string(d.bin_bytes_after) + " bytes");
    const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();

    if (global.verbose) {
      std::fprintf(stderr, "stage load           %8.3f s\n", load_s);
      for (const auto& [stage, s] : report.stage_seconds) std::fprintf(stderr, "stage %-14s %8.3f s\n", stage.c_str(), s);
      std::fprintf(stderr, "stage write          %8.3f s\n", write_s);
      for (size_t i = 0; i < report.tau_hat.size(); ++i)
        std::fprintf(stderr, "example %3zu  tau^ %.3f  w_r %8.4f  w_s %8.4f\n", i, report.tau_hat[i], report.w_r[i], report.w_s[i]);
      if (!report.objective.empty()) {
        std::fprintf(stderr, "alternating fit objective per pass:");
        for (double o : report.objective) std::fprintf(stderr, " %.6g", o);
        std::fprintf(stderr, "\n");
      }
      std::fprintf(stderr, "f_r coefficients:");
      for (double c : model.rotation_blend) std::fprintf(stderr, " %.6g", c);
      std::fprintf(stderr, "\nf_s coefficients:");
      for (double c : model.scale_blend) std::fprintf(stderr, " %.6g", c);
      std::fprintf(stderr, "\n");
    }
    log_line(global, "fitted " + std::to_string(set.examples.size()) + " examples: " + std::to_string(set.weld.size()) +
                         " welded vertices, " + std::to_string(report.free) + " free (" + std::to_string(report.anchors) +
                         " anchored to LBS), " + std::to_string(report.active_triangles) + " active triangles, formulation " +
                         formulation_name(opt.formulation));
    for (size_t k = 0; k < model.channels.size(); ++k)
      log_line(global, "channel '" + set.channels[k].name + "': " + std::to_string(model.channels[k].triangles.size()) + " of " +
                           std::to_string(report.active_triangles) + " active triangles");
    log_line(global, "wrote " + args.output);
    return 0;
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
