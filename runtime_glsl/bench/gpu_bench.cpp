// tsk_gpu_bench MODEL [--frames N]: per-frame time of the CPU reference, the Vulkan and the OpenGL
// runtime on one fitted asset, in the same run, plus the Vulkan device time of each pass (timestamp
// queries). On lavapipe/llvmpipe these are correctness references, not GPU speed (docs/building.md).
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "gpu_evaluator.h"
#include <torqueskin/bench.h>

namespace {

using namespace tsk;

template <typename Fn>
double ms_per_frame(int frames, Fn fn) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) fn(f);
    best = std::min(best, 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / frames);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tsk_gpu_bench MODEL.glb [--frames N] [--backends cpu,vulkan,gl]\n");
    return 2;
  }
  int frames = 50;
  std::string backends = "cpu,vulkan,gl";
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--backends")) backends = argv[i + 1];
  }
  try {
    const FittedAsset a = load_fitted_asset(argv[1]);
    const auto poses = benchmark_poses(a, 64);
    std::vector<float> pos(3 * a.geometry.vertex_count()), nrm(pos.size());
    // Every channel swept together (one torque per channel; one value for a one-channel model).
    std::vector<double> tq(a.model.channel_count());
    auto torque = [&](int f) {
      torques_at(a.model, 0.5 + 0.5 * std::sin(0.1 * f), tq.data());
      return tq.data();
    };
    const size_t K = tq.size();
    std::printf("%s: %zu vertices, %zu triangles, %zu free vertices, %zu active triangles, %zu torque channel(s)\n", argv[1],
                a.geometry.vertex_count(), a.geometry.triangles.size(), a.model.free_count(), a.model.active_triangles.size(), K);
    if (backends.find("cpu") != std::string::npos) {
      Evaluator ev(a.model, a.geometry, a.skeleton);
      ev.evaluate(poses[0].data(), torque(0), K, pos.data(), nrm.data());
      const double t = ms_per_frame(frames, [&](int f) { ev.evaluate(poses[f % 64].data(), torque(f), K, pos.data(), nrm.data()); });
      std::printf("  %-8s %9.3f ms/frame  (CPU reference, one thread)\n", "cpu", t);
    }
    for (GpuBackend b : {GpuBackend::Vulkan, GpuBackend::GL}) {
      if (backends.find(gpu_backend_name(b)) == std::string::npos) continue;
      GpuEvaluator ev(b, a.model, a.geometry, a.skeleton);
      ev.evaluate(poses[0].data(), torque(0), K, pos.data(), nrm.data());  // first dispatch compiles the shaders
      std::vector<double> pass_sum(gpu::kPassCount, 0.0);
      const double t = ms_per_frame(frames, [&](int f) {
        ev.evaluate(poses[f % 64].data(), torque(f), K, pos.data(), nrm.data());
        const auto ms = ev.pass_ms();
        for (size_t p = 0; p < ms.size(); ++p) pass_sum[p] += ms[p];
      });
      std::printf("  %-8s %9.3f ms/frame  (%s, %zu dispatches, %u+%u solve levels)\n", gpu_backend_name(b), t, ev.device_name().c_str(),
                  ev.dispatches_per_frame(), ev.blob().header(gpu::kHdrForwardLevels), ev.blob().header(gpu::kHdrBackwardLevels));
      if (!ev.pass_ms().empty()) {
        std::printf("           device ms per pass:");
        for (uint32_t p = 0; p < gpu::kPassCount; ++p) std::printf(" %s %.3f", gpu::kPassNames[p], pass_sum[p] / (3.0 * frames));
        std::printf("\n");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
