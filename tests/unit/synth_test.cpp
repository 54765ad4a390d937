// The sample generator: muscle model, tube mesh (seam, weights), dual-quaternion ground truth, the
// sample plan, and the files it writes (contract of samples/README.md, byte determinism).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "synth/dual_quaternion_skinning.h"
#include "synth/limb_mesh.h"
#include "synth/limb_samples.h"
#include "synth/muscle_model.h"
#include "synth/rigid_transform.h"
#include "synth/twist_sample.h"

namespace fs = std::filesystem;
using namespace tsk;
using namespace tsk::synth;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// --- a minimal GLB reader, independent of the library's loader -------------------------------

struct Glb {
  nlohmann::json json;
  std::vector<uint8_t> bin;
};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Glb read_glb(const fs::path& p) {
  const std::string b = read_bytes(p);
  auto u32 = [&b](size_t at) {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  };
  Glb g;
  EXPECT_GE(b.size(), 20u);
  EXPECT_EQ(u32(0), 0x46546C67u);
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), b.size());
  const uint32_t jlen = u32(12);
  EXPECT_EQ(u32(16), 0x4E4F534Au);
  g.json = nlohmann::json::parse(b.substr(20, jlen));
  const size_t at = 20 + jlen;
  if (at + 8 <= b.size()) {
    EXPECT_EQ(u32(at + 4), 0x004E4942u);
    g.bin.assign(b.begin() + at + 8, b.begin() + at + 8 + u32(at));
  }
  return g;
}

template <class T>
std::vector<T> accessor(const Glb& g, int index) {
  const auto& a = g.json["accessors"][index];
  const auto& v = g.json["bufferViews"][a["bufferView"].get<int>()];
  const int nc =
      std::map<std::string, int>{{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}}.at(a["type"].get<std::string>());
  const size_t n = a["count"].get<size_t>() * nc;
  const size_t off = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
  EXPECT_LE(off + n * sizeof(T), g.bin.size());
  std::vector<T> out(n);
  std::memcpy(out.data(), g.bin.data() + off, n * sizeof(T));
  return out;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("tsk_synth_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

double tri_signed_volume(const std::vector<Vec3>& p, const std::vector<uint32_t>& idx) {
  double v = 0;
  for (size_t t = 0; t < idx.size(); t += 3) v += p[idx[t]].dot(p[idx[t + 1]].cross(p[idx[t + 2]])) / 6.0;
  return v;
}

}  // namespace

// --- muscle model ------------------------------------------------------------------------------

TEST(MuscleModel, NoBulgeAtRestAngleAndZeroTorque) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const MuscleParams& m = limb_def(l).muscle;
    const BellyState rest = belly_state(m, 0.0, 0.0);
    EXPECT_EQ(rest.activation, 0.0);
    EXPECT_DOUBLE_EQ(rest.length, m.belly_length);
    EXPECT_DOUBLE_EQ(rest.radius, m.belly_radius);
    for (double u = 0.0; u < 0.5; u += 0.01)
      for (double psi = 0.0; psi < 2 * kPi; psi += 0.1) EXPECT_EQ(skin_offset(m, rest, rest, u, psi), 0.0);
  }
}

TEST(MuscleModel, MomentArmAndExcursion) {
  const MuscleParams m = limb_def(Limb::Arm).muscle;
  EXPECT_NEAR(moment_arm(m, 0.0), m.r0, 1e-15);
  EXPECT_NEAR(moment_arm(m, m.phi_peak), m.r0 + m.r1, 1e-15);
  EXPECT_EQ(excursion(m, 0.0), 0.0);
  // dE/dφ = r(φ): the excursion is the moment arm's integral (virtual work).
  for (double phi = 0.1; phi < 2.0; phi += 0.3) {
    const double h = 1e-6;
    EXPECT_NEAR((excursion(m, phi + h) - excursion(m, phi - h)) / (2 * h), moment_arm(m, phi), 1e-8);
  }
  EXPECT_THROW(moment_arm(m, -0.1), Error);
  EXPECT_THROW(moment_arm(m, 2.0 * m.phi_peak + 0.1), Error);
}

TEST(MuscleModel, ActivationFollowsTorqueThroughTheMomentArm) {
  const MuscleParams m = limb_def(Limb::Arm).muscle;
  EXPECT_NEAR(activation(m, 20.0, 0.0), 20.0 / (m.r0 * m.max_force), 1e-12);
  // Same torque, longer moment arm at 90°: less force, less activation.
  EXPECT_LT(activation(m, 20.0, 90 * kDeg), activation(m, 20.0, 0.0));
  EXPECT_EQ(activation(m, 1e4, 0.0), 1.0);  // clamped
  EXPECT_THROW(activation(m, -1.0, 0.0), Error);
  EXPECT_EQ(active_shortening(m, 0.0), 0.0);
  EXPECT_NEAR(active_shortening(m, 1.0), m.max_strain, 1e-15);
}

TEST(MuscleModel, BulgeMonotoneAndNonlinearInTorque) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    const MuscleParams& m = d.muscle;
    const BellyState rest = belly_state(m, 0.0, 0.0);
    for (double deg = 0.0; deg <= d.flex_max_deg; deg += 24.0) {
      double prev = -1.0;
      std::vector<double> h;
      for (int k = 0; k <= 8; ++k) {
        const double tau = d.torque_max * k / 8.0;
        const BellyState s = belly_state(m, deg * kDeg, tau);
        const double crest = skin_offset(m, s, rest, m.belly_center, m.side_angle);
        EXPECT_GT(crest, prev) << d.limb << " " << deg << " deg, " << tau << " N*m";
        prev = crest;
        h.push_back(crest);
      }
      // Not linear: second differences are far from zero relative to the range.
      double max_second = 0.0;
      for (size_t k = 1; k + 1 < h.size(); ++k) max_second = std::max(max_second, std::abs(h[k + 1] - 2 * h[k] + h[k - 1]));
      EXPECT_GT(max_second, 1e-3 * (h.back() - h.front())) << d.limb << " " << deg;
    }
  }
}

TEST(MuscleModel, BulgeDependsOnTheAngle) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    const MuscleParams& m = d.muscle;
    const BellyState rest = belly_state(m, 0.0, 0.0);
    auto crest = [&](double deg, double tau) {
      return skin_offset(m, belly_state(m, deg * kDeg, tau), rest, m.belly_center, m.side_angle);
    };
    // Passive: flexion shortens the flexor's belly, which thickens (monotone in the angle).
    double prev = -1.0;
    for (double deg = 0.0; deg <= d.flex_max_deg; deg += 10.0) {
      EXPECT_GT(crest(deg, 0.0), prev);
      prev = crest(deg, 0.0);
    }
    // The torque's share of the bulge changes with the angle (the moment arm changes the force).
    const double at0 = crest(0.0, d.torque_max) - crest(0.0, 0.0);
    const double at90 = crest(90.0, d.torque_max) - crest(90.0, 0.0);
    EXPECT_GT(std::abs(at0 - at90), 1e-4) << d.limb;
  }
}

TEST(MuscleModel, BellyVolumeIsPreserved) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    const MuscleParams& m = d.muscle;
    const double v0 = belly_volume(belly_state(m, 0.0, 0.0));
    for (double deg = 0.0; deg <= d.flex_max_deg; deg += 20.0) {
      for (double tau = 0.0; tau <= d.torque_max; tau += d.torque_max / 4) {
        const BellyState s = belly_state(m, deg * kDeg, tau);
        // Integrate π b(u)² numerically over the belly (midpoint rule, smooth integrand).
        const int n = 20000;
        const double a = m.belly_center - s.length / 2, du = s.length / n;
        double v = 0.0;
        for (int i = 0; i < n; ++i) {
          const double b = belly_profile(m, s, a + (i + 0.5) * du);
          v += kPi * b * b * du;
        }
        EXPECT_NEAR(v, v0, 1e-9 * v0) << d.limb << " " << deg << " deg " << tau << " N*m";
        EXPECT_NEAR(belly_volume(s), v0, 1e-12 * v0);
        EXPECT_LE(s.length, m.belly_length);
      }
    }
  }
}

// --- dual-quaternion skinning ------------------------------------------------------------------

TEST(DualQuaternionSkinning, RigidTransformIsExact) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisd(1.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  m.block<3, 1>(0, 3) = Vec3(0.4, -1.2, 2.5);
  const DualQuat dq = dual_quat_from_rigid(m);
  const double w = 1.0;
  const Vec3 p(0.7, 0.1, -0.3);
  const Vec3 expect = m.block<3, 3>(0, 0) * p + m.block<3, 1>(0, 3);
  EXPECT_LT((dual_quat_blend_apply(&dq, &w, 1, p) - expect).norm(), 1e-12);
  // q and −q are the same rotation: blending the two halves must not cancel.
  DualQuat neg = dq;
  neg.real.coeffs() *= -1.0;
  neg.dual.coeffs() *= -1.0;
  const DualQuat both[2] = {dq, neg};
  const double ww[2] = {0.5, 0.5};
  EXPECT_LT((dual_quat_blend_apply(both, ww, 2, p) - expect).norm(), 1e-12);
}

TEST(DualQuaternionSkinning, KeepsVolumeWhereLinearBlendCollapses) {
  const LimbDef d = limb_def(Limb::Arm);
  const LimbRig rig = build_limb_rig(d, 40, 24);
  const auto posed = joint_world(d, 110 * kDeg);
  std::vector<Mat4> skin(3);
  for (int j = 0; j < 3; ++j) skin[j] = posed[j] * rig.rest_world[j].inverse();
  const auto dqs = dual_quaternion_skin(rig.rest, rig.mesh.joints, rig.mesh.weights, skin);
  const auto lbs = linear_blend_skin(rig.rest, rig.mesh.joints, rig.mesh.weights, skin);
  // The closed tube's enclosed volume: LBS loses volume at the bent elbow, DQS much less.
  const double v_rest = tri_signed_volume(rig.rest, rig.mesh.indices);
  const double v_dqs = tri_signed_volume(dqs, rig.mesh.indices);
  const double v_lbs = tri_signed_volume(lbs, rig.mesh.indices);
  EXPECT_GT(v_rest, 0.0);
  EXPECT_LT(v_lbs, v_dqs);
  EXPECT_LT(std::abs(v_dqs - v_rest), 0.5 * std::abs(v_lbs - v_rest));
  // Rigid regions agree; the joint region differs by millimetres or more.
  double far = 0.0, near = 0.0;
  for (size_t v = 0; v < dqs.size(); ++v) {
    const double e = (dqs[v] - lbs[v]).norm();
    const double u = rig.mesh.axial[v];
    if (std::abs(u - 0.33) < 0.05) near = std::max(near, e);
    if (u < 0.2 || (u > 0.45 && u < 0.55)) far = std::max(far, e);
  }
  EXPECT_LT(far, 1e-9);
  EXPECT_GT(near, 5e-3);
}

// --- mesh ----------------------------------------------------------------------------------------

TEST(LimbMesh, WeightsAreNormalisedInFloatAndRigidAwayFromJoints) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    const LimbRig rig = build_limb_rig(d, d.rings, d.segments);
    const double u_mid = d.joints[1].translation.y(), u_end = u_mid + d.joints[2].translation.y();
    int blended = 0;
    for (size_t v = 0; v < rig.rest.size(); ++v) {
      const auto& w = rig.mesh.weights[v];
      const auto& j = rig.mesh.joints[v];
      float sum = 0.f;
      int nonzero = 0;
      for (int s = 0; s < 4; ++s) {
        EXPECT_GE(w[s], 0.f);
        sum += w[s];
        if (w[s] != 0.f) {
          ++nonzero;
          EXPECT_LT(j[s], 3);
        } else {
          EXPECT_EQ(j[s], 0) << "unused slots carry joint 0 (ACCESSOR_JOINTS_USED_ZERO_WEIGHT)";
        }
      }
      EXPECT_NEAR(double(w[0]) + w[1] + w[2] + w[3], 1.0, 2e-7);
      EXPECT_NEAR(sum, 1.0f, 2e-7f);
      EXPECT_LE(nonzero, 2);
      const double u = rig.mesh.axial[v];
      const bool in_blend = std::abs(u - u_mid) < d.blend_half_width[0] || std::abs(u - u_end) < d.blend_half_width[1];
      if (!in_blend) {
        EXPECT_EQ(nonzero, 1) << "u = " << u;
      }
      if (nonzero == 2) ++blended;
    }
    EXPECT_GT(blended, 3 * d.segments);  // several rings blend across each joint
  }
  // Smooth: the weight of the middle joint changes continuously across its blend.
  const std::vector<JointBlend> b = {{0.3, 0.1}, {0.6, 0.05}};
  for (double u = 0.0; u < 0.7; u += 0.001) EXPECT_LT(std::abs(joint_weights(b, u + 1e-4)[1] - joint_weights(b, u)[1]), 2e-3);
}

TEST(LimbMesh, SeamVerticesAreDuplicatedWithDifferentTexcoords) {
  const LimbMesh m = build_limb_mesh(limb_def(Limb::Arm).tube, {{0.33, 0.09}, {0.6, 0.04}}, 10, 8);
  ASSERT_EQ(m.positions.size(), size_t(10 * 9 + 2));
  int seams = 0;
  for (int i = 0; i < 10; ++i) {
    const size_t first = 1 + i * 9, copy = first + 8;
    EXPECT_EQ(m.positions[first], m.positions[copy]);
    EXPECT_EQ(m.uvs[first][0], 0.f);
    EXPECT_EQ(m.uvs[copy][0], 1.f);
    EXPECT_EQ(m.uvs[first][1], m.uvs[copy][1]);
    EXPECT_EQ(m.weld[copy], first);
    EXPECT_EQ(m.weights[copy], m.weights[first]);
    ++seams;
  }
  EXPECT_EQ(seams, 10);
  // Away from the seam no two vertices share a position.
  std::set<std::array<double, 3>> unique;
  for (size_t v = 0; v < m.positions.size(); ++v)
    if (m.weld[v] == v) unique.insert({m.positions[v].x(), m.positions[v].y(), m.positions[v].z()});
  EXPECT_EQ(unique.size(), size_t(10 * 8 + 2));
}

TEST(LimbMesh, WeldedSurfaceIsClosedAndOutward) {
  for (auto [rings, segs] : {std::pair{8, 6}, std::pair{40, 24}, std::pair{13, 31}}) {
    const LimbMesh m = build_limb_mesh(limb_def(Limb::Leg).tube, {{0.46, 0.1}, {0.91, 0.05}}, rings, segs);
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t < m.indices.size(); t += 3)
      for (int c = 0; c < 3; ++c) {
        const uint32_t a = m.weld[m.indices[t + c]], b = m.weld[m.indices[t + (c + 1) % 3]];
        ASSERT_NE(a, b) << "degenerate triangle " << t / 3;
        ++directed[{a, b}];
      }
    // Closed and consistently oriented: every directed edge once, and its reverse once.
    for (const auto& [e, n] : directed) {
      EXPECT_EQ(n, 1);
      EXPECT_EQ(directed.count({e.second, e.first}), 1u);
    }
    EXPECT_EQ(m.indices.size() / 3, size_t(2 * segs * rings));
    EXPECT_GT(tri_signed_volume(m.positions, m.indices), 0.0);  // outward (counter-clockwise) winding
  }
  EXPECT_THROW(build_limb_mesh(limb_def(Limb::Arm).tube, {{0.33, 0.09}, {0.6, 0.04}}, 3, 24), Error);
  EXPECT_THROW(build_limb_mesh(limb_def(Limb::Arm).tube, {{0.33, 0.09}, {0.6, 0.04}}, 40, 5), Error);
}

TEST(LimbMesh, NormalsAreUnitAndEqualAcrossTheSeam) {
  const LimbDef d = limb_def(Limb::Arm);
  const LimbRig rig = build_limb_rig(d, 12, 10);
  for (size_t v = 0; v < rig.rest.size(); ++v) {
    EXPECT_NEAR(rig.rest_normals[v].norm(), 1.0, 1e-12);
    EXPECT_EQ(rig.rest_normals[v], rig.rest_normals[rig.mesh.weld[v]]);
  }
}

// --- rig -----------------------------------------------------------------------------------------

TEST(LimbRig, LengthsAndRestRotations) {
  for (auto [l, length] : {std::pair{Limb::Arm, 0.794}, std::pair{Limb::Leg, 1.015}}) {
    const LimbDef d = limb_def(l);
    const LimbRig rig = build_limb_rig(d, d.rings, d.segments);
    // Root pole (at the root joint) to tip pole: the limb's rest length.
    const Vec3 root = rig.rest_world[0].block<3, 1>(0, 3);
    EXPECT_NEAR((rig.rest.front() - root).norm(), 0.0, 1e-6);
    EXPECT_NEAR((rig.rest.back() - rig.rest.front()).norm(), length, 1e-6);
    double maxd = 0.0;
    for (const Vec3& p : rig.rest) maxd = std::max(maxd, (p - root).dot((rig.rest.back() - root).normalized()));
    EXPECT_NEAR(maxd, length, 1e-6);
    // Joints on a straight chain from the root toward the tip, and non-identity rest rotations.
    const Vec3 axis = rig.rest_world[0].block<3, 3>(0, 0) * Vec3::UnitY();  // the root bone's +Y
    for (int j = 0; j < 3; ++j) {
      const Vec3 p = rig.rest_world[j].block<3, 1>(0, 3);
      EXPECT_LT(((p - root) - axis * (p - root).dot(axis)).norm(), 1e-12);
      EXPECT_GT(Eigen::AngleAxisd(d.joints[j].rotation).angle(), 5 * kDeg) << d.joints[j].name;
    }
  }
}

TEST(LimbRig, ExampleGroundTruth) {
  const LimbDef d = limb_def(Limb::Arm);
  const LimbRig rig = build_limb_rig(d, d.rings, d.segments);
  // Rest angle, zero torque: the rest mesh exactly.
  const auto y0 = example_positions(rig, 0.0, 0.0);
  for (size_t v = 0; v < y0.size(); ++v) EXPECT_LT((y0[v] - rig.rest[v]).norm(), 1e-12);
  // Torque lifts the skin on the muscle's side of the upper arm only, outward, by millimetres.
  const auto a = example_positions(rig, 60 * kDeg, 0.0);
  const auto b = example_positions(rig, 60 * kDeg, d.torque_max);
  double best = 0.0;
  size_t at = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    const double e = (b[v] - a[v]).norm();
    if (e > best) best = e, at = v;
    if (rig.mesh.axial[v] > d.joints[1].translation.y()) {
      EXPECT_EQ(e, 0.0);
    }
  }
  EXPECT_GT(best, 2e-3);
  EXPECT_LT(best, 2e-2);
  EXPECT_LT(std::abs(std::remainder(rig.mesh.around[at] - d.muscle.side_angle, 2 * kPi)), 20 * kDeg);
  // No triangle inverts anywhere in the range (positive deformation-gradient determinant).
  for (double deg : {0.0, 60.0, 120.0}) {
    const auto y = example_positions(rig, deg * kDeg, d.torque_max);
    const auto& I = rig.mesh.indices;
    for (size_t t = 0; t < I.size(); t += 3) {
      const Vec3 n0 = (rig.rest[I[t + 1]] - rig.rest[I[t]]).cross(rig.rest[I[t + 2]] - rig.rest[I[t]]);
      const Vec3 n1 = (y[I[t + 1]] - y[I[t]]).cross(y[I[t + 2]] - y[I[t]]);
      Mat3 V, W;
      V << rig.rest[I[t + 1]] - rig.rest[I[t]], rig.rest[I[t + 2]] - rig.rest[I[t]], n0 / std::sqrt(n0.norm());
      W << y[I[t + 1]] - y[I[t]], y[I[t + 2]] - y[I[t]], n1 / std::sqrt(n1.norm());
      EXPECT_GT((W * V.inverse()).determinant(), 0.0) << deg << " deg, triangle " << t / 3;
    }
  }
}

// The parent-joint held-out examples: the root turned 30° / 60° beyond rest, which on the limb
// samples moves the limb rigidly about the root joint (the muscle crosses the torque joint only).
TEST(LimbRig, ParentTurnMovesTheLimbRigidlyAboutTheRoot) {
  const LimbDef d = limb_def(Limb::Leg);
  const LimbRig rig = build_limb_rig(d, 16, 10);
  const std::vector<ExampleSpec> plan = plan_parent_heldout(d);
  ASSERT_EQ(plan.size(), 8u);
  for (size_t k = 0; k < plan.size(); ++k) {
    const ExampleSpec& e = plan[k];
    EXPECT_EQ(e.parent_deg, k < 4 ? 30.0 : 60.0);
    EXPECT_EQ(e.flexion_deg, 15.0 + 30.0 * double(k % 4));
    EXPECT_GT(e.torque, d.torque_min);
    EXPECT_LE(e.torque, d.torque_max);
    const auto turned = example_positions(rig, e.flexion_deg * kDeg, e.torque, e.parent_deg * kDeg);
    const auto straight = example_positions(rig, e.flexion_deg * kDeg, e.torque);
    // G = the root's turned world transform times the inverse of its rest one.
    const Mat4 g = joint_world(d, 0.0, e.parent_deg * kDeg)[0] * joint_world(d, 0.0)[0].inverse();
    EXPECT_NEAR(Eigen::AngleAxisd(Mat3(g.block<3, 3>(0, 0))).angle(), e.parent_deg * kDeg, 1e-12);
    double worst = 0.0, moved = 0.0;
    for (size_t v = 0; v < turned.size(); ++v) {
      const Vec3 want = g.block<3, 3>(0, 0) * straight[v] + g.block<3, 1>(0, 3);
      worst = std::max(worst, (turned[v] - want).norm());
      moved = std::max(moved, (turned[v] - straight[v]).norm());
    }
    EXPECT_LT(worst, 1e-9) << "example " << k;
    EXPECT_GT(moved, 0.1) << "example " << k;  // the turn is not a no-op
  }
}

// --- plan ----------------------------------------------------------------------------------------

TEST(SamplePlan, DefaultGridHasMinAndMaxAtEveryAngle) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    const SamplePlan p = plan_samples(d, d.angles, d.torques);
    EXPECT_GE(p.examples.size(), 30u);
    std::map<double, std::set<double>> by_angle;
    for (const auto& e : p.examples) by_angle[e.flexion_deg].insert(e.torque);
    EXPECT_EQ(by_angle.size(), size_t(d.angles));
    for (const auto& [deg, torques] : by_angle) {
      EXPECT_EQ(*torques.begin(), d.torque_min) << deg;
      EXPECT_EQ(*torques.rbegin(), d.torque_max) << deg;
      EXPECT_GE(torques.size(), 3u);
    }
    EXPECT_EQ(by_angle.begin()->first, d.flex_min_deg);
    EXPECT_EQ(by_angle.rbegin()->first, d.flex_max_deg);
    // Held out: ~10, strictly between training angles, torques off the grid and inside the range.
    EXPECT_EQ(p.heldout.size(), 10u);
    std::set<double> grid;
    for (const auto& e : p.examples) grid.insert(e.torque);
    for (const auto& h : p.heldout) {
      EXPECT_EQ(by_angle.count(h.flexion_deg), 0u);
      EXPECT_GT(h.flexion_deg, d.flex_min_deg);
      EXPECT_LT(h.flexion_deg, d.flex_max_deg);
      EXPECT_GT(h.torque, d.torque_min);
      EXPECT_LT(h.torque, d.torque_max);
      for (double g : grid) EXPECT_GT(std::abs(h.torque - g), 0.1 * (d.torque_max - d.torque_min) / (d.torques - 1));
    }
  }
  EXPECT_THROW(plan_samples(limb_def(Limb::Arm), 1, 5), Error);
  EXPECT_THROW(plan_samples(limb_def(Limb::Arm), 6, 1), Error);
  EXPECT_THROW(plan_samples(limb_def(Limb::Arm), 1000, 1000), Error);
  EXPECT_THROW(parse_limb("tail"), Error);
}

// --- files ---------------------------------------------------------------------------------------

TEST(SynthFiles, FollowTheContract) {
  for (Limb l : {Limb::Arm, Limb::Leg}) {
    const LimbDef d = limb_def(l);
    TempDir dir(d.limb + "_contract");
    const SynthResult r = write_limb_samples(l, dir.path.string(), {});
    EXPECT_EQ(r.examples, 30);
    EXPECT_EQ(r.heldout, 10);

    const Glb rig = read_glb(dir.path / "rig.glb");
    const auto& j = rig.json;
    EXPECT_EQ(j["asset"]["generator"], "torqueskin synth");
    EXPECT_EQ(j["asset"]["version"], "2.0");
    EXPECT_EQ(j["scene"], 0);
    const auto& nodes = j["nodes"];
    ASSERT_EQ(nodes.size(), 4u);
    EXPECT_EQ(nodes[0]["name"], d.mesh_name);
    EXPECT_EQ(nodes[0]["mesh"], 0);
    EXPECT_EQ(nodes[0]["skin"], 0);
    EXPECT_FALSE(nodes[0].contains("translation") || nodes[0].contains("rotation") || nodes[0].contains("matrix"));
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(nodes[k + 1]["name"], d.joints[k].name);
      EXPECT_EQ(nodes[k + 1]["translation"].size(), 3u);
      EXPECT_EQ(nodes[k + 1]["rotation"].size(), 4u);
    }
    EXPECT_EQ(nodes[1]["children"], nlohmann::json::array({2}));
    EXPECT_EQ(nodes[2]["children"], nlohmann::json::array({3}));
    EXPECT_EQ(j["scenes"][0]["nodes"], nlohmann::json::array({0, 1}));
    ASSERT_EQ(j["meshes"].size(), 1u);
    ASSERT_EQ(j["meshes"][0]["primitives"].size(), 1u);
    const auto& prim = j["meshes"][0]["primitives"][0];
    const auto& att = prim["attributes"];
    const auto& acc = j["accessors"];
    const size_t nv = acc[att["POSITION"].get<int>()]["count"];
    EXPECT_EQ(nv, size_t(r.vertices));
    EXPECT_TRUE(acc[att["POSITION"].get<int>()].contains("min"));
    EXPECT_TRUE(acc[att["POSITION"].get<int>()].contains("max"));
    EXPECT_EQ(acc[att["JOINTS_0"].get<int>()]["componentType"], 5121);
    EXPECT_EQ(acc[att["JOINTS_0"].get<int>()]["type"], "VEC4");
    EXPECT_EQ(acc[att["WEIGHTS_0"].get<int>()]["componentType"], 5126);
    EXPECT_EQ(acc[att["TEXCOORD_0"].get<int>()]["type"], "VEC2");
    EXPECT_EQ(acc[prim["indices"].get<int>()]["componentType"], 5123);
    const auto& skin = j["skins"][0];
    EXPECT_EQ(skin["joints"], nlohmann::json::array({1, 2, 3}));
    EXPECT_EQ(acc[skin["inverseBindMatrices"].get<int>()]["type"], "MAT4");
    // Stored weights sum to 1 within 2e-7; the seam shows as equal positions with different UVs.
    const auto w = accessor<float>(rig, att["WEIGHTS_0"]);
    for (size_t v = 0; v < nv; ++v) EXPECT_NEAR(double(w[4 * v]) + w[4 * v + 1] + w[4 * v + 2] + w[4 * v + 3], 1.0, 2e-7);
    const auto pos = accessor<float>(rig, att["POSITION"]);
    const auto uv = accessor<float>(rig, att["TEXCOORD_0"]);
    std::map<std::array<float, 3>, std::vector<size_t>> same;
    for (size_t v = 0; v < nv; ++v) same[{pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]}].push_back(v);
    size_t seam = 0;
    for (const auto& [p, vs] : same)
      if (vs.size() == 2 && uv[2 * vs[0]] != uv[2 * vs[1]]) ++seam;
    EXPECT_EQ(seam, size_t(d.rings));

    // Manifest: exact keys in order, files present, examples without skins, same topology.
    const auto man = nlohmann::ordered_json::parse(read_bytes(dir.path / "manifest.json"));
    std::vector<std::string> keys;
    for (auto it = man.begin(); it != man.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"rig", "mesh", "torque", "examples"}));
    EXPECT_EQ(man["rig"], "rig.glb");
    EXPECT_EQ(man["mesh"], d.mesh_name);
    EXPECT_EQ(man["torque"]["joint"], d.joints[1].name);
    EXPECT_EQ(man["torque"]["min"].get<double>(), d.torque_min);
    EXPECT_EQ(man["torque"]["max"].get<double>(), d.torque_max);
    EXPECT_EQ(man["torque"]["unit"], "N*m");
    EXPECT_EQ(man["examples"].size(), 30u);
    EXPECT_EQ(man["examples"][0]["file"], "examples/000.glb");
    const auto ho = nlohmann::ordered_json::parse(read_bytes(dir.path / "heldout.json"));
    EXPECT_EQ(ho["rig"], "rig.glb");
    EXPECT_EQ(ho["examples"].size(), 10u);
    EXPECT_EQ(ho["examples"][0]["file"], "heldout/000.glb");
    for (const auto* list : {&man, &ho}) {
      for (const auto& e : (*list)["examples"]) {
        const Glb ex = read_glb(dir.path / e["file"].get<std::string>());
        EXPECT_FALSE(ex.json.contains("skins"));
        EXPECT_EQ(ex.json["nodes"].size(), 4u);
        EXPECT_EQ(ex.json["nodes"][0]["name"], d.mesh_name);
        EXPECT_FALSE(ex.json["nodes"][0].contains("skin"));
        for (int k = 0; k < 3; ++k) EXPECT_EQ(ex.json["nodes"][k + 1]["name"], d.joints[k].name);
        // Only the torque joint's rotation differs from the rig's.
        EXPECT_EQ(ex.json["nodes"][1]["rotation"], j["nodes"][1]["rotation"]);
        EXPECT_EQ(ex.json["nodes"][3]["rotation"], j["nodes"][3]["rotation"]);
        const auto& p = ex.json["meshes"][0]["primitives"];
        ASSERT_EQ(p.size(), 1u);
        EXPECT_EQ(ex.json["accessors"][p[0]["attributes"]["POSITION"].get<int>()]["count"], nv);
        EXPECT_TRUE(p[0]["attributes"].contains("NORMAL"));
        EXPECT_EQ(accessor<uint16_t>(ex, p[0]["indices"]), accessor<uint16_t>(rig, prim["indices"]));
        EXPECT_EQ(ex.json["asset"]["extras"]["torque"].get<double>(), e["torque"].get<double>());
      }
    }
  }
}

TEST(SynthFiles, BytesAreDeterministicAndStaleExamplesGo) {
  TempDir a("det_a"), b("det_b");
  SynthOptions o;
  o.rings = 12;
  o.segments = 9;
  o.angles = 3;
  o.torques = 4;
  // b first gets a bigger run: the smaller rerun must remove the extra example files.
  SynthOptions big = o;
  big.angles = 5;
  write_limb_samples(Limb::Leg, b.path.string(), big);
  write_limb_samples(Limb::Leg, a.path.string(), o);
  write_limb_samples(Limb::Leg, b.path.string(), o);
  std::vector<std::string> fa, fb;
  for (const auto& e : fs::recursive_directory_iterator(a.path))
    if (e.is_regular_file()) fa.push_back(fs::relative(e.path(), a.path).string());
  for (const auto& e : fs::recursive_directory_iterator(b.path))
    if (e.is_regular_file()) fb.push_back(fs::relative(e.path(), b.path).string());
  std::sort(fa.begin(), fa.end());
  std::sort(fb.begin(), fb.end());
  EXPECT_EQ(fa, fb);
  // rig + 2 manifests, 3×4 examples, 2×2 held out, 3 parent-joint manifests and 8 examples
  EXPECT_EQ(fa.size(), size_t(3 + 12 + 4 + 3 + 8));
  for (const auto& f : fa) EXPECT_EQ(read_bytes(a.path / f), read_bytes(b.path / f)) << f;
}

TEST(SynthFiles, LargeMeshUsesUint32Indices) {
  TempDir dir("big");
  SynthOptions o;
  o.rings = 300;
  o.segments = 220;  // 66,302 vertices, 132,000 triangles
  o.angles = 2;
  o.torques = 2;
  const SynthResult r = write_limb_samples(Limb::Arm, dir.path.string(), o);
  EXPECT_GE(r.triangles, 25000);
  EXPECT_GE(r.vertices, 65536);
  const Glb rig = read_glb(dir.path / "rig.glb");
  const auto& prim = rig.json["meshes"][0]["primitives"][0];
  EXPECT_EQ(rig.json["accessors"][prim["indices"].get<int>()]["componentType"], 5125);
  EXPECT_THROW(write_limb_samples(Limb::Arm, dir.path.string(), SynthOptions{4000, 4000, 0, 0}), Error);
}

// The twist sample's point: its wrist twist spreads over the forearm in the dual-quaternion ground
// truth, which keeps the section's radius, while LBS of the same weights shrinks it where the weights
// are half and half (by cos(ω/2): the candy wrapper that frees the fit's vertices).
TEST(TwistSample, DqsKeepsTheSectionWhereLbsCollapsesIt) {
  const LimbDef d = twist_def();
  const LimbRig rig = build_limb_rig(d, 60, 24);
  const double twist = kMaxTwistDeg * kDeg;
  const std::array<Mat4, 3> posed = joint_world(d, 0.0, 0.0, twist);
  std::vector<Mat4> skin(3);
  for (int j = 0; j < 3; ++j) skin[j] = posed[j] * rigid_inverse(rig.rest_world[j]);
  const std::vector<Vec3> dqs = dual_quaternion_skin(rig.rest, rig.mesh.joints, rig.mesh.weights, skin);
  const std::vector<Vec3> lbs = linear_blend_skin(rig.rest, rig.mesh.joints, rig.mesh.weights, skin);
  // Radii about the limb axis (the root's +Y; the limb is straight at flexion 0).
  const Mat4 to_limb = rigid_inverse(rig.rest_world[0]);
  auto radius = [&](const Vec3& p) {
    const Vec3 q = to_limb.block<3, 3>(0, 0) * p + to_limb.block<3, 1>(0, 3);
    return std::hypot(q.x(), q.z());
  };
  size_t mid = 0;  // the vertex whose wrist weight is closest to one half
  double best = 1.0;
  for (size_t v = 0; v < rig.rest.size(); ++v) {
    double w_wrist = 0.0;
    for (int s = 0; s < 4; ++s)
      if (rig.mesh.joints[v][s] == 2) w_wrist += rig.mesh.weights[v][s];
    if (std::abs(w_wrist - 0.5) < best && radius(rig.rest[v]) > 0.02) best = std::abs(w_wrist - 0.5), mid = v;
    EXPECT_NEAR(radius(dqs[v]), radius(rig.rest[v]), 1e-6) << "vertex " << v;
  }
  ASSERT_LT(best, 0.05);
  EXPECT_NEAR(radius(lbs[mid]) / radius(rig.rest[mid]), std::cos(twist / 2.0), 0.05);
  // The twist is spread over the forearm: the skin there turns part of the way, not all of it.
  const Vec3 a = to_limb.block<3, 3>(0, 0) * rig.rest[mid] + to_limb.block<3, 1>(0, 3);
  const Vec3 b = to_limb.block<3, 3>(0, 0) * dqs[mid] + to_limb.block<3, 1>(0, 3);
  const double turned = std::abs(std::remainder(std::atan2(b.x(), b.z()) - std::atan2(a.x(), a.z()), 2.0 * kPi));
  EXPECT_GT(turned, 0.3 * twist);
  EXPECT_LT(turned, 0.7 * twist);
}
