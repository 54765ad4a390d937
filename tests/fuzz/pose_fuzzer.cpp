// libFuzzer target for pose's loader entry: the fitted model or the pose file replaced by the input
// (tests/fuzz/fuzz_inputs.h), loaded from memory (the hardened glTF entry, the extension reader and
// its consistency checks, the pose matcher) and, when both load, evaluated once on the CPU.
// tsk::Error is the expected answer to bad input; anything else is a finding.
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/pose.h>

#include <exception>
#include <vector>

#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (size_t(1) << 22)) return 0;
  static const std::map<std::string, std::string> files = tsk_fuzz::load_files();
  const tsk_fuzz::Mutation m = tsk_fuzz::split_input(data, size, 2);
  try {
    const tsk::FittedAsset asset = tsk::load_fitted_asset_from_memory(m.target == 0 ? m.bytes : files.at("model.glb"), "model.glb", "");
    std::vector<std::string> warnings;
    const std::vector<tsk::Mat4> local =
        tsk::load_pose_from_memory(m.target == 1 ? m.bytes : files.at("pose.glb"), "pose.glb", "", asset.skeleton, &warnings);
    tsk::Evaluator ev(asset.model, asset.geometry, asset.skeleton);
    std::vector<float> positions(3 * asset.geometry.vertex_count()), normals(positions.size());
    ev.evaluate(local.data(), 0.5 * (asset.model.torque_min + asset.model.torque_max), positions.data(), normals.data());
  } catch (const tsk::Error&) {
    // a clear error: the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pose_fuzzer: raw library exception reached the caller: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
