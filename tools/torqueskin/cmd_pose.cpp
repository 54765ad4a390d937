// `torqueskin pose MODEL --pose POSE --torque T -o POSED [--backend cpu|vulkan|gl]`: one frame on the
// CPU reference runtime, or on the GLSL compute runtime through Vulkan (lavapipe when there is no
// GPU) or headless OpenGL 4.5 (EGL; llvmpipe when there is no GPU).
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/pose.h>

#include <cmath>

#include "commands.h"
#include "exit_status.h"
#include "log.h"
#include "torque_option.h"
#ifdef TSK_HAVE_GPU
#include <gpu_evaluator.h>  // torqueskin_gpu's public header
#endif

namespace tsk::cli {

int run_pose(const GlobalArgs& global, const PoseArgs& args) {
  try {
    FittedAsset asset = load_fitted_asset(args.model, {args.node});
    for (const auto& w : asset.warnings) warn(w);
    std::vector<std::string> warnings;
    const std::vector<Mat4> local = load_pose(args.pose, asset.skeleton, &warnings);
    for (const auto& w : warnings) warn(w);
    check_output_against_inputs(args.output);  // the model, the pose file and their buffers
    std::vector<std::string> torque_notes;
    const std::vector<double> torques = resolve_torques(parse_torque_option(args.torque), asset.model, asset.skeleton, torque_notes);
    for (const auto& w : torque_notes) warn(w);
    std::vector<float> positions(3 * asset.geometry.vertex_count()), normals(positions.size());
    if (args.backend == "cpu") {
      Evaluator evaluator(asset.model, asset.geometry, asset.skeleton);
      evaluator.evaluate(local.data(), torques.data(), torques.size(), positions.data(), normals.data());
    } else {
#ifdef TSK_HAVE_GPU
      const GpuBackend backend = args.backend == "vulkan" ? GpuBackend::Vulkan : GpuBackend::GL;
      GpuEvaluator evaluator(backend, asset.model, asset.geometry, asset.skeleton);
      if (global.verbose) log_line(global, "backend: " + evaluator.device_name());
      evaluator.evaluate(local.data(), torques.data(), torques.size(), positions.data(), normals.data());
#else
      return report_error("this torqueskin was built without the GLSL runtime (TSK_BUILD_GLSL=OFF or glslc missing); use --backend cpu", 2);
#endif
    }
    write_posed_mesh(args.output, asset.geometry, asset.skeleton.name[asset.model.mesh_node], positions, normals);
    log_line(global, "wrote " + args.output);
    return 0;
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
