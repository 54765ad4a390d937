// `torqueskin reattach OPTIMIZED --model FITTED -o OUT`: the fitted model carried over to a rewritten
// copy of its asset; prints what the position match used (quantization, tolerance) and found.
#include <torqueskin/reattach.h>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

int run_reattach(const GlobalArgs& global, const ReattachArgs& args) {
  try {
    ReattachOptions options;
    options.fitted_node = args.node;
    options.tolerance = args.tolerance;
    const ReattachSummary s = reattach_model(args.optimized, args.model, args.output, options);
    for (const auto& w : s.warnings) warn(w);
    const PositionQuantization& q = s.quantization;
    log_line(global, "POSITION: " + q.component_type + (q.normalized ? " normalized" : "") +
                         (q.quantized ? ", quantized: step " + readable_number(q.step) + " (" + readable_number(q.world_step) +
                                            " in the skinned space)"
                                      : ", not quantized") +
                         "; match tolerance " + readable_number(q.tolerance) + " (" + readable_number(q.tolerance / q.model_diagonal) +
                         " of the rest bounding-box diagonal)");
    log_line(global, "matched " + std::to_string(s.gltf_vertices) + " glTF vertices (the fitted mesh had " +
                         std::to_string(s.model_gltf_vertices) + ") to " + std::to_string(s.welded_vertices) +
                         " welded vertices, farthest " + readable_number(s.max_match_distance) + "; " + std::to_string(s.triangles) +
                         " triangles, " + std::to_string(s.reordered_triangles) + " moved or rotated; rest positions moved by at most " +
                         readable_number(s.max_rest_shift));
    for (const auto& n : s.notes) log_line(global, n);
    log_line(global, "wrote " + args.output);
    return 0;
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
