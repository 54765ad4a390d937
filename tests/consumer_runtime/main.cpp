// One evaluated frame of a real fitted asset through the installed runtime component alone:
//   runtime_consumer FITTED.glb POSE.glb TORQUE OUT.f32
// loads the asset and the pose, evaluates one frame on the CPU and writes the positions as raw
// little-endian float32 (3 per glTF vertex). install_consumer.sh compares them with `torqueskin pose`.
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/pose.h>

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
  try {
    const tsk::FittedAsset asset = tsk::load_fitted_asset(argv[1]);
    std::vector<std::string> warnings;
    const std::vector<tsk::Mat4> local = tsk::load_pose(argv[2], asset.skeleton, &warnings);
    tsk::Evaluator evaluator(asset.model, asset.geometry, asset.skeleton);
    const size_t n = asset.geometry.vertex_count();
    std::vector<float> positions(3 * n), normals(3 * n);
    evaluator.evaluate(local.data(), std::strtod(argv[3], nullptr), positions.data(), normals.data());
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
  } catch (const tsk::Error& e) {
    std::fprintf(stderr, "runtime_consumer: %s\n", e.what());
    return 1;
  }
}
