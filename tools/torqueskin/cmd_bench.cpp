// `torqueskin bench MODEL`: per-frame CPU time of the torque-skinning evaluation against plain linear
// blend skinning of the same mesh, one thread, measured in the same run (machines here are noisy:
// the ratio is the figure that means something).
#include <torqueskin/bench.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

namespace {

// Best per-frame time of each over `reps` alternating repetitions (torque skinning, then LBS, then
// welded LBS, ...): interleaving exposes all three to the same load, and the best repetition is the
// least disturbed one.
template <typename A, typename B, typename C>
std::array<double, 3> seconds_per_frame(int frames, int reps, A a, B b, C c) {
  std::array<double, 3> best = {1e300, 1e300, 1e300};
  auto time = [&](auto& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) fn(f);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / frames;
  };
  for (int rep = 0; rep < reps; ++rep) {
    best[0] = std::min(best[0], time(a));
    best[1] = std::min(best[1], time(b));
    best[2] = std::min(best[2], time(c));
  }
  return best;
}

// The evaluation's steps, as named in the report.
const std::pair<const char*, double EvaluatorStageTimes::*> kStages[] = {
    {"skeleton", &EvaluatorStageTimes::skeleton},   {"skinning", &EvaluatorStageTimes::skinning},
    {"features", &EvaluatorStageTimes::features},   {"right_hand_side", &EvaluatorStageTimes::right_hand_side},
    {"triangles", &EvaluatorStageTimes::triangles}, {"solve", &EvaluatorStageTimes::solve},
    {"scatter", &EvaluatorStageTimes::scatter},     {"normals", &EvaluatorStageTimes::normals}};

// Per step, its mean per frame in the repetition where that step was fastest.
template <typename A>
EvaluatorStageTimes best_stage_times(Evaluator& ev, int frames, int reps, A a) {
  EvaluatorStageTimes best;
  for (const auto& s : kStages) best.*s.second = 1e300;
  ev.set_stage_timing(true);
  for (int rep = 0; rep < reps; ++rep) {
    EvaluatorStageTimes sum;
    for (int f = 0; f < frames; ++f) {
      a(f);
      for (const auto& s : kStages) sum.*s.second += ev.stage_times().*s.second;
    }
    for (const auto& s : kStages) best.*s.second = std::min(best.*s.second, sum.*s.second / frames);
  }
  ev.set_stage_timing(false);
  return best;
}

}  // namespace

int run_bench(const GlobalArgs& global, const BenchArgs& args) {
  try {
    FittedAsset a = load_fitted_asset(args.model, {args.node});
    Evaluator ev(a.model, a.geometry, a.skeleton);
    const int distinct = 64;
    const auto poses = benchmark_poses(a, distinct);
    std::vector<float> pos(3 * a.geometry.vertex_count()), nrm(pos.size());
    // Every channel swept together over its range; the torques buffer is allocated once.
    std::vector<double> torques(a.model.channel_count());
    torques_at(a.model, 0.0, torques.data());
    // Warm up caches and branch predictors once.
    ev.evaluate(poses[0].data(), torques.data(), torques.size(), pos.data(), nrm.data());
    ev.evaluate_lbs(poses[0].data(), pos.data(), nrm.data());
    ev.evaluate_lbs_welded(poses[0].data(), pos.data(), nrm.data());
    const int reps = args.repetitions;
    auto tsk_frame = [&](int f) {
      torques_at(a.model, 0.5 + 0.5 * std::sin(0.1 * f), torques.data());
      ev.evaluate(poses[f % distinct].data(), torques.data(), torques.size(), pos.data(), nrm.data());
    };
    const auto [t_tsk, t_lbs, t_welded] = seconds_per_frame(
        args.frames, reps, tsk_frame, [&](int f) { ev.evaluate_lbs(poses[f % distinct].data(), pos.data(), nrm.data()); },
        [&](int f) { ev.evaluate_lbs_welded(poses[f % distinct].data(), pos.data(), nrm.data()); });
    const double ratio = t_tsk / t_lbs, ratio_welded = t_tsk / t_welded;
    const size_t welded = a.model.welded_count(), free = a.model.free_count();
    const double free_fraction = welded ? double(free) / double(welded) : 0.0;
    // Timed separately: the clock reads would otherwise be part of the figures above.
    const EvaluatorStageTimes stages = args.stages ? best_stage_times(ev, args.frames, reps, tsk_frame) : EvaluatorStageTimes{};
    if (args.format == "json") {
      nlohmann::ordered_json j = {{"model", args.model},
                                  {"vertices", a.geometry.vertex_count()},
                                  {"triangles", a.geometry.triangles.size()},
                                  {"welded_vertices", welded},
                                  {"free_vertices", free},
                                  {"free_fraction", free_fraction},
                                  {"active_triangles", a.model.active_triangles.size()},
                                  {"frames", args.frames},
                                  {"repetitions", reps},
                                  {"tsk_ms_per_frame", 1e3 * t_tsk},
                                  {"lbs_ms_per_frame", 1e3 * t_lbs},
                                  {"ratio", ratio},
                                  {"lbs_welded_ms_per_frame", 1e3 * t_welded},
                                  {"ratio_welded", ratio_welded}};
      if (args.stages)
        for (const auto& s : kStages)
          j["stages"][s.first] = {{"ms_per_frame", 1e3 * (stages.*s.second)}, {"lbs_frames", stages.*s.second / t_lbs}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s: %zu vertices (%zu welded), %zu triangles, %zu free vertices (%.1f%% of the welded), %zu active triangles\n",
                  args.model.c_str(), a.geometry.vertex_count(), welded, a.geometry.triangles.size(), free, 100.0 * free_fraction,
                  a.model.active_triangles.size());
      std::printf("torque skinning  %9.4f ms/frame\n", 1e3 * t_tsk);
      std::printf("LBS              %9.4f ms/frame (every glTF vertex)\n", 1e3 * t_lbs);
      std::printf("LBS, welded      %9.4f ms/frame (welded vertices, scattered to their glTF copies)\n", 1e3 * t_welded);
      std::printf("ratio            %9.2f (one thread, best of %d alternating repetitions x %d frames)\n", ratio, reps, args.frames);
      std::printf("ratio, welded    %9.2f (against the welded LBS)\n", ratio_welded);
      if (args.stages) {
        std::printf("steps of the torque skinning (each its best repetition; in ms and in LBS frames):\n");
        for (const auto& s : kStages) std::printf("  %-16s %9.4f ms  %5.2f\n", s.first, 1e3 * (stages.*s.second), stages.*s.second / t_lbs);
        std::printf("  %-16s %9.4f ms  %5.2f\n", "sum", 1e3 * stages.total(), stages.total() / t_lbs);
      }
    }
    (void)global;
    return finish_stdout(0);
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
