#include "fit/moving_joints.h"

#include <torqueskin/skeleton.h>

#include <algorithm>

#include "fit/example_set.h"
#include "model/pose_features.h"

namespace tsk {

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

}  // namespace tsk
