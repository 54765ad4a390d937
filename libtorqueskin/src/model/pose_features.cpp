#include "model/pose_features.h"

#include <torqueskin/skeleton.h>

#include "model/rotation.h"

namespace tsk {

Vec3 relative_rotation(const Mat4& local, const Quat& rest_rotation) {
  return rotation_log(rotation_part(local) * rest_rotation.toRotationMatrix().transpose());
}

Mat3 frame_rotation(const Mat4& world, const Mat3& rest_world_rotation) { return rotation_part(world) * rest_world_rotation.transpose(); }

void pose_features(const std::vector<int>& nodes, const std::vector<Quat>& rest_rotation, const Mat4* local, double* x) {
  for (size_t j = 0; j < nodes.size(); ++j) {
    const Vec3 t = relative_rotation(local[nodes[j]], rest_rotation[j]);
    double* o = x + 9 * j;
    o[0] = t.x();
    o[1] = t.y();
    o[2] = t.z();
    o[3] = t.x() * t.x();
    o[4] = t.y() * t.y();
    o[5] = t.z() * t.z();
    o[6] = t.x() * t.y();
    o[7] = t.x() * t.z();
    o[8] = t.y() * t.z();
  }
  x[9 * nodes.size()] = 1.0;
}

}  // namespace tsk
