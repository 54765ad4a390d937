// Dual-quaternion skinning (Kavan, Collins, Žára, O'Sullivan 2008, "Geometric skinning with
// approximate dual quaternion blending"): the ground-truth skin of the synthetic examples. With the
// same weights it keeps the volume that linear blend skinning loses at a bent joint, so the examples
// differ from LBS there even without a muscle; linear_blend_skin is here as the reference it differs from.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <cstdint>
#include <vector>

namespace tsk::synth {

// Unit dual quaternion real + ε·dual of a rigid transform: dual = ½ (0, t) · real.
struct DualQuat {
  Quat real = Quat::Identity();
  Quat dual = Quat(0.0, 0.0, 0.0, 0.0);
};

// From a rigid 4×4 transform (rotation block must be orthonormal with det +1).
DualQuat dual_quat_from_rigid(const Mat4& m);

// Blends dual quaternions with weights, each flipped onto the hemisphere of the one with the largest
// weight (q and −q are the same transform), and applies the normalised result to p.
Vec3 dual_quat_blend_apply(const DualQuat* dq, const double* w, int n, const Vec3& p);

// Skins rest positions with up to four (joint, weight) pairs per vertex; skin[j] is joint j's world
// transform times its inverse bind matrix. Zero weights are skipped.
std::vector<Vec3> dual_quaternion_skin(const std::vector<Vec3>& rest, const std::vector<std::array<uint8_t, 4>>& joints,
                                       const std::vector<std::array<float, 4>>& weights, const std::vector<Mat4>& skin);

// Linear blend skinning with the same inputs.
std::vector<Vec3> linear_blend_skin(const std::vector<Vec3>& rest, const std::vector<std::array<uint8_t, 4>>& joints,
                                    const std::vector<std::array<float, 4>>& weights, const std::vector<Mat4>& skin);

}  // namespace tsk::synth
