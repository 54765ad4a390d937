// `torqueskin pose MODEL --pose POSE [--torque T] -o POSED [--backend cpu|vulkan|gl]`: one frame on the
// CPU reference runtime, or on the GLSL compute runtime through Vulkan (lavapipe when there is no
// GPU) or headless OpenGL 4.5 (EGL; llvmpipe when there is no GPU).
// `--animation CLIP --time T` samples one of the model's clips (joints and torque) instead of a pose
// file; `--animation CLIP --frames A:B:STEP -o DIR` writes DIR/frame_0000.glb, ... one per time.
#include <torqueskin/animation.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/pose.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "exit_status.h"
#include "frame_range.h"
#include "log.h"
#include "torque_option.h"
#ifdef TSK_HAVE_GPU
#include <gpu_evaluator.h>  // torqueskin_gpu's public header
#endif

namespace tsk::cli {

namespace {

namespace fs = std::filesystem;

// The option combinations, checked before any work (FileError: a bad option, exit 2).
void check_pose_options(const PoseArgs& args) {
  if (args.pose.empty() == args.animation.empty())
    throw FileError(args.pose.empty() ? "pose: give --pose POSE_FILE or --animation CLIP" : "pose: give --pose or --animation, not both");
  if (args.animation.empty() && (!args.time.empty() || !args.frames.empty()))
    throw FileError("pose: --time and --frames sample a clip; give --animation CLIP with them");
  if (!args.animation.empty() && args.time.empty() == args.frames.empty())
    throw FileError(args.time.empty() ? "pose: --animation needs --time T (one frame) or --frames A:B:STEP (a sequence)"
                                      : "pose: give --time or --frames, not both");
  if (args.frames.empty()) {
    check_output_path(args.output, "--output", {".glb", ".gltf"});
    return;
  }
  std::error_code ec;
  if (fs::exists(args.output, ec) && !fs::is_directory(args.output, ec))
    throw FileError("--output " + args.output + ": exists and is not a folder; --frames writes one file per frame into a folder");
  fs::path folder = fs::path(args.output).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "DIR/" names DIR
  const fs::path parent = folder.parent_path();
  if (!fs::exists(args.output, ec) && !parent.empty() && !fs::is_directory(parent, ec))
    throw FileError("--output " + args.output + ": the folder " + parent.string() + " does not exist; create it first");
}

// One evaluator for every frame, on the backend asked for.
class FrameEvaluator {
 public:
  FrameEvaluator(const GlobalArgs& global, const PoseArgs& args, const FittedAsset& asset) {
    if (args.backend == "cpu") {
      cpu_ = std::make_unique<Evaluator>(asset.model, asset.geometry, asset.skeleton);
      return;
    }
#ifdef TSK_HAVE_GPU
    const GpuBackend backend = args.backend == "vulkan" ? GpuBackend::Vulkan : GpuBackend::GL;
    gpu_ = std::make_unique<GpuEvaluator>(backend, asset.model, asset.geometry, asset.skeleton);
    if (global.verbose) log_line(global, "backend: " + gpu_->device_name());
#else
    (void)global;
    (void)asset;
    throw FileError("this torqueskin was built without the GLSL runtime (TSK_BUILD_GLSL=OFF or glslc missing); use --backend cpu");
#endif
  }
  void evaluate(const std::vector<Mat4>& local, const std::vector<double>& torques, std::vector<float>& positions,
                std::vector<float>& normals) {
    if (cpu_) return cpu_->evaluate(local.data(), torques.data(), torques.size(), positions.data(), normals.data());
#ifdef TSK_HAVE_GPU
    gpu_->evaluate(local.data(), torques.data(), torques.size(), positions.data(), normals.data());
#endif
  }

 private:
  std::unique_ptr<Evaluator> cpu_;
#ifdef TSK_HAVE_GPU
  std::unique_ptr<GpuEvaluator> gpu_;
#endif
};

}  // namespace

int run_pose(const GlobalArgs& global, const PoseArgs& args) {
  try {
    check_pose_options(args);
    const std::vector<double> frame_times = args.frames.empty() ? std::vector<double>() : parse_frame_range(args.frames);
    FittedAsset asset = load_fitted_asset(args.model, {args.node});
    for (const auto& w : asset.warnings) warn(w);
    const TorqueOption torque_option = args.torque.empty() ? TorqueOption{} : parse_torque_option(args.torque);
    std::vector<float> positions(3 * asset.geometry.vertex_count()), normals(positions.size());
    const std::string mesh_name = asset.skeleton.name[asset.model.mesh_node];
    if (args.animation.empty()) {
      std::vector<std::string> warnings;
      const std::vector<Mat4> local = load_pose(args.pose, asset.skeleton, &warnings);
      for (const auto& w : warnings) warn(w);
      check_output_against_inputs(args.output);  // the model, the pose file and their buffers
      std::vector<std::string> torque_notes;
      const std::vector<double> torques = resolve_torques(torque_option, asset.model, asset.skeleton, torque_notes);
      for (const auto& w : torque_notes) warn(w);
      FrameEvaluator evaluator(global, args, asset);
      evaluator.evaluate(local, torques, positions, normals);
      write_posed_mesh(args.output, asset.geometry, mesh_name, positions, normals);
      log_line(global, "wrote " + args.output);
      return 0;
    }
    const size_t clip = find_clip(asset, args.animation);
    const std::vector<double> times = frame_times.empty() ? std::vector<double>{std::strtod(args.time.c_str(), nullptr)} : frame_times;
    std::vector<std::string> paths;
    if (frame_times.empty()) {
      paths.push_back(args.output);
    } else {
      for (size_t i = 0; i < times.size(); ++i) paths.push_back((fs::path(args.output) / frame_file_name(i, times.size())).string());
    }
    for (const std::string& p : paths) check_output_against_inputs(p);
    FrameEvaluator evaluator(global, args, asset);
    if (!frame_times.empty()) {
      std::error_code ec;
      fs::create_directory(args.output, ec);
      if (ec && !fs::is_directory(args.output))
        throw FileError("--output " + args.output + ": the folder cannot be created (" + ec.message() + ")");
    }
    for (size_t i = 0; i < times.size(); ++i) {
      const ClipSample sample = sample_clip(asset, clip, times[i]);
      std::vector<std::string> torque_notes;
      const std::vector<double> torques = resolve_torques(torque_option, asset.model, asset.skeleton, torque_notes, &sample);
      if (i == 0)
        for (const auto& w : torque_notes) warn(w);  // the same for every frame: said once
      evaluator.evaluate(sample.locals, torques, positions, normals);
      write_posed_mesh(paths[i], asset.geometry, mesh_name, positions, normals);
    }
    if (frame_times.empty())
      log_line(global, "wrote " + args.output);
    else
      log_line(global, "wrote " + std::to_string(paths.size()) + " frames to " + args.output + " (" + frame_file_name(0, paths.size()) +
                           " ... " + frame_file_name(paths.size() - 1, paths.size()) + ")");
    return 0;
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
