#include "runtime/bench_poses.h"

#include <cmath>

#include "model/rotation.h"

namespace tsk {

std::vector<std::vector<Mat4>> benchmark_poses(const FittedAsset& a, int count) {
  std::vector<std::vector<Mat4>> poses;
  for (int i = 0; i < count; ++i) {
    std::vector<Mat4> local = a.skeleton.rest_local;
    const double phase = 2.0 * M_PI * i / count;
    for (size_t j = 0; j < a.model.feature_nodes.size(); ++j) {
      const int n = a.model.feature_nodes[j];
      const Vec3 axis = Vec3(0.3 * std::sin(phase + static_cast<double>(j)), 0.2, 1.0).normalized();
      local[n].block<3, 3>(0, 0) = rotation_exp(axis * (0.6 + 0.5 * std::sin(phase))) * local[n].block<3, 3>(0, 0);
    }
    poses.push_back(local);
  }
  return poses;
}

}  // namespace tsk
