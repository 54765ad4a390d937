// Newton–Euler over the subtree a joint drives (docs/dynamics.md, "Inverse dynamics"): about the
// joint's position o, the moment it supplies balances the subtree's rate of change of angular momentum
// less the moment of gravity,
//   τ = Σ_segments [(c − o) × m (a − g) + I α + ω × I ω] + Σ_payloads (p − o) × m_p (a_p − g),
// every quantity in world space at the frame's time; the joint's reaction force acts at o and has no
// moment there.
#include <torqueskin/dynamics.h>
#include <torqueskin/skeleton.h>

#include <cmath>

#include "dynamics/motion_derivatives.h"
#include "dynamics/number_text.h"

namespace tsk {

namespace {

using dynamics::derivative_window;
using dynamics::local_polynomial_derivatives;

// Rotation vector of R (angle ≤ π), robust near 0 and π.
Vec3 rotation_vector(const Mat3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Mat4 affine_inverse(const Mat4& m) {
  Mat4 inv = Mat4::Identity();
  const Mat3 a = m.topLeftCorner<3, 3>().inverse();
  inv.topLeftCorner<3, 3>() = a;
  inv.topRightCorner<3, 1>() = -a * m.topRightCorner<3, 1>();
  return inv;
}

std::vector<bool> subtree_of(const Skeleton& skeleton, int root) {
  std::vector<bool> in(skeleton.size(), false);
  for (size_t n = 0; n < skeleton.size(); ++n) {
    int p = static_cast<int>(n);
    for (size_t steps = 0; p >= 0 && steps <= skeleton.size(); ++steps, p = skeleton.parent[p])  // bounded: cycles end
      if (p == root) {
        in[n] = true;
        break;
      }
  }
  return in;
}

void check_motion(const Skeleton& skeleton, const Motion& motion) {
  const size_t n = motion.times.size();
  if (n < 3) throw Error("inverse dynamics: the motion has " + std::to_string(n) + " frames; velocities and accelerations need at least 3");
  if (motion.locals.size() != n) throw Error("inverse dynamics: the motion has a different number of times and poses (internal)");
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(motion.times[k]) || (k > 0 && !(motion.times[k] > motion.times[k - 1])))
      throw Error("inverse dynamics: frame " + std::to_string(k) + "'s time is not finite or not after the previous frame's");
    if (motion.locals[k].size() != skeleton.size())
      throw Error("inverse dynamics: frame " + std::to_string(k) + " gives " + std::to_string(motion.locals[k].size()) +
                  " local transforms for " + std::to_string(skeleton.size()) + " nodes (internal)");
  }
}

// The axis in the parent's frame: the joint's rotation relative to rest at the frame where it is largest.
Vec3 dominant_axis(const Skeleton& skeleton, int joint, const Motion& motion, double& largest_angle) {
  const Mat3 rest = rotation_part(skeleton.rest_local[joint]);
  Vec3 best = Vec3::Zero();
  largest_angle = 0.0;
  for (const auto& locals : motion.locals) {
    const Vec3 r = rotation_vector(rotation_part(locals[joint]) * rest.transpose());
    if (r.norm() > largest_angle) {
      largest_angle = r.norm();
      best = r;
    }
  }
  return largest_angle > 0.0 ? Vec3(best / largest_angle) : best;
}

}  // namespace

JointTorque joint_torque(const Skeleton& skeleton, const std::vector<int>& segment_nodes, const MassProperties& masses, int torque_node,
                         const std::vector<Payload>& payloads, const Motion& motion, const DynamicsOptions& options) {
  check_motion(skeleton, motion);
  if (torque_node < 0 || static_cast<size_t>(torque_node) >= skeleton.size())
    throw Error("inverse dynamics: torque joint " + std::to_string(torque_node) + " is not a node of the skeleton");
  if (segment_nodes.size() != masses.segments.size())
    throw Error("inverse dynamics: " + std::to_string(segment_nodes.size()) + " segment nodes for " +
                std::to_string(masses.segments.size()) + " segments (internal)");
  const std::vector<bool> in_chain = subtree_of(skeleton, torque_node);
  for (const Payload& p : payloads) {
    if (!std::isfinite(p.mass) || !(p.mass > 0.0))
      throw Error("inverse dynamics: payload mass " + dynamics::number_text(p.mass) + " kg is not a positive finite number");
    if (p.node < 0 || static_cast<size_t>(p.node) >= skeleton.size() || !in_chain[p.node])
      throw Error("inverse dynamics: the payload's joint " +
                  (p.node >= 0 && static_cast<size_t>(p.node) < skeleton.size() ? skeleton.label(p.node) : std::to_string(p.node)) +
                  " is not in the chain the torque joint " + skeleton.label(torque_node) +
                  " drives (the joint and its descendants); hold the payload at one of those joints");
  }
  const size_t n = motion.times.size();
  JointTorque out;
  out.times = motion.times;
  std::vector<size_t> chain;
  for (size_t s = 0; s < segment_nodes.size(); ++s) {
    const int node = segment_nodes[s];
    if (node < 0 || static_cast<size_t>(node) >= skeleton.size()) throw Error("inverse dynamics: segment node out of range (internal)");
    if (in_chain[node] && masses.segments[s].mass > 0.0) chain.push_back(s);
  }
  std::vector<Mat4> rest_world, world;
  compute_world(skeleton, skeleton.rest_local, rest_world);

  // Per frame: each chain segment's COM and rotation (rigid with its node since rest), the payloads'
  // positions, the joint's position and its parent's rotation.
  const size_t bodies = chain.size(), points = payloads.size();
  std::vector<Vec3> com(n * bodies), payload_pos(n * points), joint_pos(n);
  std::vector<Mat3> rotation(n * bodies), parent_rotation(n);
  std::vector<Mat4> rest_inverse(bodies);
  for (size_t b = 0; b < bodies; ++b) rest_inverse[b] = affine_inverse(rest_world[segment_nodes[chain[b]]]);
  for (size_t k = 0; k < n; ++k) {
    compute_world(skeleton, motion.locals[k], world);
    for (size_t b = 0; b < bodies; ++b) {
      const Mat4 delta = world[segment_nodes[chain[b]]] * rest_inverse[b];
      const SegmentMass& seg = masses.segments[chain[b]];
      com[k * bodies + b] = (delta * seg.com.homogeneous()).head<3>();
      rotation[k * bodies + b] = rotation_part(delta);
    }
    for (size_t p = 0; p < points; ++p) payload_pos[k * points + p] = world[payloads[p].node].topRightCorner<3, 1>();
    joint_pos[k] = world[torque_node].topRightCorner<3, 1>();
    const int parent = skeleton.parent[torque_node];
    parent_rotation[k] = parent >= 0 ? rotation_part(world[parent]) : Mat3::Identity();
  }

  double largest_angle = 0.0;
  out.axis_parent =
      options.axis.squaredNorm() > 0.0 ? Vec3(options.axis.normalized()) : dominant_axis(skeleton, torque_node, motion, largest_angle);
  const bool use_mean_moment = out.axis_parent.squaredNorm() == 0.0 || (options.axis.squaredNorm() == 0.0 && largest_angle < 1e-6);

  std::vector<Vec3> series(2 * static_cast<size_t>(std::max(options.smoothing_half_width, 1)) + 1);
  out.moment.assign(n, Vec3::Zero());
  for (size_t k = 0; k < n; ++k) {
    size_t first = 0, size = 0;
    derivative_window(k, n, options.smoothing_half_width, first, size);
    const Vec3 o = joint_pos[k];
    Vec3 tau = Vec3::Zero();
    for (size_t b = 0; b < bodies; ++b) {
      const SegmentMass& seg = masses.segments[chain[b]];
      for (size_t i = 0; i < size; ++i) series[i] = com[(first + i) * bodies + b];
      const Vec3 a = local_polynomial_derivatives(motion.times, series.data(), first, size, k).second;
      // Angular velocity and acceleration: derivatives of log(R(t) R(t_k)ᵀ) at t_k (exact there).
      const Mat3& rk = rotation[k * bodies + b];
      for (size_t i = 0; i < size; ++i) series[i] = rotation_vector(rotation[(first + i) * bodies + b] * rk.transpose());
      const dynamics::Derivatives d = local_polynomial_derivatives(motion.times, series.data(), first, size, k);
      const Mat3 inertia = rk * seg.inertia * rk.transpose();
      const Vec3& w = d.first;
      tau += (com[k * bodies + b] - o).cross(seg.mass * (a - options.gravity)) + inertia * d.second + w.cross(inertia * w);
    }
    for (size_t p = 0; p < points; ++p) {
      for (size_t i = 0; i < size; ++i) series[i] = payload_pos[(first + i) * points + p];
      const Vec3 a = local_polynomial_derivatives(motion.times, series.data(), first, size, k).second;
      tau += (payload_pos[k * points + p] - o).cross(payloads[p].mass * (a - options.gravity));
    }
    out.moment[k] = tau;
  }
  if (use_mean_moment) {
    Vec3 mean = Vec3::Zero();
    for (size_t k = 0; k < n; ++k) mean += parent_rotation[k].transpose() * out.moment[k];
    out.axis_parent = mean.norm() > 0.0 ? Vec3(mean.normalized()) : Vec3::UnitX();
    out.warnings.push_back("the torque joint " + skeleton.label(torque_node) +
                           " does not turn in this motion; its torque is the moment's component along the mean moment's direction");
  }
  out.torque.resize(n);
  for (size_t k = 0; k < n; ++k) out.torque[k] = out.moment[k].dot(parent_rotation[k] * out.axis_parent);
  return out;
}

}  // namespace tsk
