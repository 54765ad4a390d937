// One evaluated frame of a real fitted asset through the installed runtime component alone, built
// as an engine without exceptions would be (-fno-exceptions, <torqueskin/runtime_noexcept.h>):
//   runtime_consumer FITTED.glb POSE.glb TORQUE OUT.f32
// loads the asset and the pose, evaluates one frame on the CPU and writes the positions as raw
// little-endian float32 (3 per glTF vertex). install_consumer.sh compares them with `torqueskin pose`.
#include <torqueskin/runtime_noexcept.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: runtime_consumer FITTED.glb POSE.glb TORQUE OUT.f32\n");
    return 2;
  }
  std::string error;
  tsk::FittedAsset asset;
  if (!tsk::try_load_fitted_asset(argv[1], {}, asset, &error)) {
    std::fprintf(stderr, "runtime_consumer: %s\n", error.c_str());
    return 1;
  }
  // A missing file is reported, not thrown.
  tsk::FittedAsset missing;
  if (tsk::try_load_fitted_asset(std::string(argv[1]) + ".missing", {}, missing, &error) || error.empty()) {
    std::fprintf(stderr, "runtime_consumer: loading a missing file did not fail with a message\n");
    return 1;
  }
  std::vector<tsk::Mat4> local;
  if (!tsk::try_load_pose(argv[2], asset.skeleton, local, nullptr, &error)) {
    std::fprintf(stderr, "runtime_consumer: %s\n", error.c_str());
    return 1;
  }
  const std::unique_ptr<tsk::Evaluator> evaluator = tsk::try_make_evaluator(asset, &error);
  if (!evaluator) {
    std::fprintf(stderr, "runtime_consumer: %s\n", error.c_str());
    return 1;
  }
  const size_t n = asset.geometry.vertex_count();
  std::vector<float> positions(3 * n), normals(3 * n);
  evaluator->evaluate(local.data(), std::strtod(argv[3], nullptr), positions.data(), normals.data());
  for (float v : positions)
    if (!std::isfinite(v)) {
      std::fprintf(stderr, "runtime_consumer: non-finite position\n");
      return 1;
    }
  std::FILE* f = std::fopen(argv[4], "wb");
  if (!f || std::fwrite(positions.data(), sizeof(float), positions.size(), f) != positions.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "runtime_consumer: cannot write %s\n", argv[4]);
    return 1;
  }
  std::printf("runtime_consumer: %zu vertices evaluated (%zu free)\n", n, asset.model.free_count());
  return 0;
}
