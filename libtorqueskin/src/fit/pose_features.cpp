#include "fit/pose_features.h"

#include <algorithm>

#include "fit/example_set.h"
#include "fit/polar.h"

namespace tsk {

Vec3 relative_rotation(const Mat4& local, const Quat& rest_rotation) {
  return rotation_log(rotation_part(local) * rest_rotation.toRotationMatrix().transpose());
}

std::vector<int> moving_joints(const ExampleSet& set, double min_angle) {
  std::vector<int> joints = set.rig.joints;
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  std::vector<int> out;
  for (int j : joints) {
    const Quat rest(rotation_part(set.skeleton.rest_local[j]));
    for (const auto& e : set.examples)
      if (relative_rotation(e.local[j], rest).norm() > min_angle) {
        out.push_back(j);
        break;
      }
  }
  return out;
}

void pose_features(const std::vector<int>& nodes, const std::vector<Quat>& rest_rotation, const Mat4* local, double* x) {
  for (size_t j = 0; j < nodes.size(); ++j) {
    const Vec3 t = relative_rotation(local[nodes[j]], rest_rotation[j]);
    x[3 * j] = t.x();
    x[3 * j + 1] = t.y();
    x[3 * j + 2] = t.z();
  }
  x[3 * nodes.size()] = 1.0;
}

}  // namespace tsk
