// Inverse dynamics against closed forms (docs/dynamics.md): mass properties of meshes whose volume,
// centre and inertia are known, a static arm holding a mass, a pendulum, a rotated chain, a payload
// on a deeper joint, and derivatives that stay exact for constant acceleration.
#include <gtest/gtest.h>
#include <torqueskin/dynamics.h>
#include <torqueskin/skeleton.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "dynamics/motion_derivatives.h"
#include "dynamics/torque_track_writer.h"

namespace tsk {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = kStandardGravity;

Mat4 transform(const Vec3& t, const Quat& q = Quat::Identity()) {
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() = t;
  return m;
}

Quat rot(double angle, const Vec3& axis) { return Quat(Eigen::AngleAxisd(angle, axis.normalized())); }

// A chain of nodes, each the child of the previous one, with the given local rest transforms.
Skeleton chain(const std::vector<Mat4>& rest) {
  Skeleton s;
  for (size_t i = 0; i < rest.size(); ++i) {
    s.parent.push_back(static_cast<int>(i) - 1);
    s.name.push_back("n" + std::to_string(i));
    s.rest_local.push_back(rest[i]);
    s.order.push_back(static_cast<int>(i));
  }
  return s;
}

// A polygonal tube of `sides` sides and radius r from `a` to `b` (rings along it), skinned per vertex
// by `segment_of(fraction along the tube)`; `capped`: both ends closed by a centre vertex.
SkinnedSurface tube(const Vec3& a, const Vec3& b, double r, int sides, int rings, bool capped, size_t segments,
                    const std::function<uint16_t(double)>& segment_of) {
  SkinnedSurface s;
  s.segment_count = segments;
  const Vec3 axis = (b - a).normalized();
  const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  s.influence_offset.push_back(0);
  auto add_vertex = [&](const Vec3& p, double f) {
    s.positions.push_back(p);
    s.influence_segment.push_back(segment_of(f));
    s.influence_weight.push_back(1.0);
    s.influence_offset.push_back(static_cast<uint32_t>(s.influence_segment.size()));
  };
  for (int i = 0; i <= rings; ++i) {
    const double f = static_cast<double>(i) / rings;
    for (int j = 0; j < sides; ++j) {
      const double phi = 2 * kPi * j / sides;
      add_vertex(a + f * (b - a) + r * (std::cos(phi) * e1 + std::sin(phi) * e2), f);
    }
  }
  auto idx = [&](int i, int j) { return static_cast<uint32_t>(i * sides + (j % sides)); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      s.triangles.push_back({idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)});
      s.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)});
    }
  if (capped) {
    const auto c0 = static_cast<uint32_t>(s.positions.size());
    add_vertex(a, 0.0);
    const auto c1 = static_cast<uint32_t>(s.positions.size());
    add_vertex(b, 1.0);
    for (int j = 0; j < sides; ++j) {
      s.triangles.push_back({c0, idx(0, j + 1), idx(0, j)});
      s.triangles.push_back({c1, idx(rings, j), idx(rings, j + 1)});
    }
  }
  return s;
}

double prism_volume(double r, int sides, double length) { return 0.5 * sides * r * r * std::sin(2 * kPi / sides) * length; }

TEST(MassProperties, ClosedPrismVolumeCentreAndInertia) {
  const double r = 0.04, len = 0.3;
  const Vec3 a(0.1, 0.2, -0.3), b = a + len * Vec3(1, 2, 2).normalized();
  const SkinnedSurface s = tube(a, b, r, 64, 12, true, 1, [](double) { return uint16_t(0); });
  const MassProperties m = mass_properties(s, 1000.0, "prism");
  const double v = prism_volume(r, 64, len);
  EXPECT_NEAR(m.closed_volume, v, 1e-12);
  EXPECT_NEAR(m.segments[0].volume, v, 1e-12);
  EXPECT_NEAR(m.segments[0].mass, 1000.0 * v, 1e-9);
  EXPECT_LT((m.segments[0].com - 0.5 * (a + b)).norm(), 1e-12);
  // Cylinder's inertia (the 64-gon is within 0.2% of the circle): ½ m r² about the axis, m (3r² + L²)/12 across.
  const Vec3 axis = (b - a).normalized();
  const double mass = m.segments[0].mass;
  EXPECT_NEAR(axis.dot(m.segments[0].inertia * axis), 0.5 * mass * r * r, 0.01 * 0.5 * mass * r * r);
  const Vec3 across = axis.unitOrthogonal();
  const double i_perp = mass * (3 * r * r + len * len) / 12;
  EXPECT_NEAR(across.dot(m.segments[0].inertia * across), i_perp, 0.01 * i_perp);
  EXPECT_EQ(m.boundary_loops, 0u);
}

TEST(MassProperties, OpenTubeIsCappedAndSplitByWeights) {
  // An open tube (two boundary loops) whose first half is skinned to segment 0, second to segment 1:
  // each half is a prism of half the length; the cut is perpendicular to the axis.
  const double r = 0.05, len = 0.4;
  const Vec3 a(0, 0, 0), b(0, -len, 0);
  const SkinnedSurface s = tube(a, b, r, 48, 20, false, 2, [](double f) { return uint16_t(f < 0.5 ? 0 : 1); });
  const MassProperties m = mass_properties(s, kMuscleDensity, "open tube");
  EXPECT_EQ(m.boundary_loops, 2u);
  const double v = prism_volume(r, 48, len);
  EXPECT_NEAR(m.closed_volume, v, 1e-12);
  // Rings at f = 0.5 carry segment 1, the band between f = 0.45 and 0.5 blends linearly: each
  // segment's share is its rigid part plus half the blended band.
  EXPECT_NEAR(m.segments[0].volume + m.segments[1].volume, v, 1e-12);
  EXPECT_NEAR(m.segments[0].volume, v * 0.475, 1e-12);
  EXPECT_NEAR(m.segments[1].volume, v * 0.525, 1e-12);
  EXPECT_NEAR(m.segments[1].com.y(), -len * (1 - 0.525 / 2), 2e-3 * len);
}

TEST(MassProperties, RefusesInsideOutMesh) {
  SkinnedSurface s = tube(Vec3::Zero(), Vec3(0, 1, 0), 0.1, 16, 4, true, 1, [](double) { return uint16_t(0); });
  for (Triangle& t : s.triangles) std::swap(t[1], t[2]);
  try {
    mass_properties(s, kMuscleDensity, "arm.glb: mesh 'arm_mesh'");
    FAIL() << "an inside-out mesh was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("arm.glb: mesh 'arm_mesh'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not positive"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mass_properties(tube(Vec3::Zero(), Vec3(0, 1, 0), 0.1, 16, 4, true, 1, [](double) { return uint16_t(0); }), -1.0, "m"),
               Error);
}

TEST(MassProperties, RefusesASurfaceThatIsNotAnOrientedManifold) {
  SkinnedSurface s = tube(Vec3::Zero(), Vec3(0, 1, 0), 0.1, 16, 4, true, 1, [](double) { return uint16_t(0); });
  s.triangles.push_back(s.triangles[3]);  // one edge now used twice in the same direction
  EXPECT_THROW(mass_properties(s, kMuscleDensity, "dup"), Error);
  // Two holes that touch at one vertex (ring 2, side 1): the triangles of quads (1, 0) and (2, 1)
  // that meet only there, removed; that vertex starts two boundary edges.
  SkinnedSurface holes = tube(Vec3::Zero(), Vec3(0, 1, 0), 0.1, 16, 4, true, 1, [](double) { return uint16_t(0); });
  holes.triangles.erase(holes.triangles.begin() + 2 * (2 * 16 + 1));
  holes.triangles.erase(holes.triangles.begin() + 2 * (1 * 16 + 0));
  EXPECT_THROW(mass_properties(holes, kMuscleDensity, "holes"), Error);
  // One hole alone is capped: the volume is the prism's again.
  SkinnedSurface hole = tube(Vec3::Zero(), Vec3(0, 1, 0), 0.1, 16, 4, true, 1, [](double) { return uint16_t(0); });
  hole.triangles.erase(hole.triangles.begin() + 2 * (1 * 16 + 0));
  const MassProperties m = mass_properties(hole, kMuscleDensity, "hole");
  EXPECT_EQ(m.boundary_loops, 1u);
  EXPECT_NEAR(m.closed_volume, prism_volume(0.1, 16, 1.0), 1e-12);
}

// Shoulder at the origin, upper arm hanging along −Y, the elbow at (0, −0.33, 0), the wrist 0.27 further
// along the forearm; the elbow flexes about its local +X.
constexpr double kUpper = 0.33, kFore = 0.27;

Skeleton arm(const Quat& root = Quat::Identity(), const Quat& elbow_rest = Quat::Identity()) {
  return chain({transform(Vec3(0.2, 1.4, 0), root), transform(Vec3(0, -kUpper, 0), elbow_rest), transform(Vec3(0, -kFore, 0))});
}

Motion static_motion(const Skeleton& s, int joint, const Quat& local_rotation, int frames = 5) {
  Motion m;
  for (int k = 0; k < frames; ++k) {
    m.times.push_back(k / 30.0);
    std::vector<Mat4> locals = s.rest_local;
    locals[joint].topLeftCorner<3, 3>() = local_rotation.toRotationMatrix();
    m.locals.push_back(locals);
  }
  return m;
}

MassProperties no_segments(size_t n) {
  MassProperties m;
  m.segments.resize(n);
  return m;
}

TEST(InverseDynamics, StaticArmHoldingAMassAtZeroAndNinetyDegrees) {
  const Skeleton s = arm();
  const double mass = 10.0;
  DynamicsOptions o;
  o.axis = Vec3::UnitX();
  for (const double deg : {0.0, 30.0, 90.0}) {
    const double theta = deg * kPi / 180;
    const JointTorque t = joint_torque(s, {0, 1, 2}, no_segments(3), 1, {{mass, 2}}, static_motion(s, 1, rot(theta, Vec3::UnitX())), o);
    for (const double tau : t.torque) EXPECT_NEAR(tau, mass * kG * kFore * std::sin(theta), 1e-8) << deg;
  }
  // The dominant axis needs no hint when the joint is flexed, and its sign makes holding positive.
  const JointTorque t = joint_torque(s, {0, 1, 2}, no_segments(3), 1, {{mass, 2}}, static_motion(s, 1, rot(kPi / 2, Vec3::UnitX())));
  EXPECT_NEAR(t.torque[2], mass * kG * kFore, 1e-8);
  EXPECT_LT((t.axis_parent - Vec3::UnitX()).norm(), 1e-12);
}

TEST(InverseDynamics, StaticForearmSegmentFromItsMesh) {
  // The forearm's own mass from a mesh: a prism along it skinned to the elbow, centred at L/2.
  const Skeleton s = arm();
  std::vector<Mat4> rest_world;
  compute_world(s, s.rest_local, rest_world);
  const Vec3 elbow = rest_world[1].topRightCorner<3, 1>(), wrist = rest_world[2].topRightCorner<3, 1>();
  const SkinnedSurface mesh = tube(elbow, wrist, 0.035, 40, 10, true, 3, [](double) { return uint16_t(1); });
  const MassProperties m = mass_properties(mesh, kMuscleDensity, "forearm");
  const double forearm = kMuscleDensity * prism_volume(0.035, 40, kFore);
  const double theta = kPi / 2;
  const JointTorque t = joint_torque(s, {0, 1, 2}, m, 1, {{2.0, 2}}, static_motion(s, 1, rot(theta, Vec3::UnitX())));
  const double expected = (2.0 * kFore + forearm * kFore / 2) * kG;
  EXPECT_NEAR(t.torque[0], expected, 1e-9 * expected);
}

TEST(InverseDynamics, PendulumWithKnownMotion) {
  // A rod (prism mesh) and a bob at its end swing about the pivot's X axis, θ(t) = A sin Ω t:
  // τ = I_pivot θ̈ + (m_bob l + m_rod l/2) g sin θ.
  const double l = 0.5, r = 0.02, bob = 3.0, amplitude = 0.9, omega = 2.5;
  const Skeleton s = chain({transform(Vec3(0, 2, 0)), transform(Vec3(0, -l, 0))});
  const SkinnedSurface mesh = tube(Vec3(0, 2, 0), Vec3(0, 2 - l, 0), r, 48, 10, true, 1, [](double) { return uint16_t(0); });
  const MassProperties m = mass_properties(mesh, kMuscleDensity, "rod");
  const double rod = m.segments[0].mass;
  EXPECT_NEAR(rod, kMuscleDensity * prism_volume(r, 48, l), 1e-9);
  const double i_pivot = bob * l * l + rod * (3 * r * r + l * l) / 12 + rod * l * l / 4;
  Motion motion;
  for (int k = 0; k <= 90; ++k) {
    const double t = k / 30.0;
    motion.times.push_back(t);
    std::vector<Mat4> locals = s.rest_local;
    locals[0].topLeftCorner<3, 3>() = rot(amplitude * std::sin(omega * t), Vec3::UnitX()).toRotationMatrix();
    motion.locals.push_back(locals);
  }
  const JointTorque jt = joint_torque(s, {0}, m, 0, {{bob, 1}}, motion);
  double peak = 0, worst = 0;
  size_t worst_frame = 0;
  for (size_t k = 0; k < motion.times.size(); ++k) {
    const double t = motion.times[k], theta = amplitude * std::sin(omega * t);
    const double accel = -amplitude * omega * omega * std::sin(omega * t);
    const double expected = i_pivot * accel + (bob * l + rod * l / 2) * kG * std::sin(theta);
    peak = std::max(peak, std::abs(expected));
    if (std::abs(jt.torque[k] - expected) > worst) worst_frame = k;
    worst = std::max(worst, std::abs(jt.torque[k] - expected));
  }
  EXPECT_LT(worst, 0.01 * peak) << "worst " << worst << " of peak " << peak;
  std::printf("pendulum: worst %g (frame %zu) of peak %g N*m\n", worst, worst_frame, peak);
}

TEST(InverseDynamics, RotatedChainGivesTheSameTorque) {
  // The whole arm turned 40° about the vertical and its elbow's rest twisted 25° about the forearm:
  // gravity sees the same lever, so τ = m g L sin θ still.
  const Quat root = rot(0.7, Vec3::UnitY()), twist = rot(25 * kPi / 180, Vec3::UnitY());
  const Skeleton s = arm(root, twist);
  const double theta = 70 * kPi / 180, mass = 5.0;
  const JointTorque t = joint_torque(s, {0, 1, 2}, no_segments(3), 1, {{mass, 2}}, static_motion(s, 1, twist * rot(theta, Vec3::UnitX())));
  EXPECT_NEAR(t.torque[1], mass * kG * kFore * std::sin(theta), 1e-8);
  // Tilting everything, gravity with it, changes nothing either.
  const Quat tilt = rot(1.1, Vec3(1, 0.3, -0.5));
  const Skeleton tilted = arm(tilt * root, twist);
  DynamicsOptions o;
  o.gravity = tilt * Vec3(0, -kG, 0);
  const JointTorque u =
      joint_torque(tilted, {0, 1, 2}, no_segments(3), 1, {{mass, 2}}, static_motion(tilted, 1, twist * rot(theta, Vec3::UnitX())), o);
  EXPECT_NEAR(u.torque[1], mass * kG * kFore * std::sin(theta), 1e-8);
}

TEST(InverseDynamics, PayloadOnADeeperJoint) {
  // A fingertip node 0.1 beyond the wrist: the elbow carries the lever to the fingertip; the shoulder,
  // with the upper arm raised 90° forward and the elbow flexed 90° up, the horizontal lever kUpper.
  Skeleton s =
      chain({transform(Vec3(0.2, 1.4, 0)), transform(Vec3(0, -kUpper, 0)), transform(Vec3(0, -kFore, 0)), transform(Vec3(0, -0.1, 0))});
  const double mass = 4.0;
  const JointTorque elbow = joint_torque(s, {0, 1, 2, 3}, no_segments(4), 1, {{mass, 3}}, static_motion(s, 1, rot(kPi / 2, Vec3::UnitX())));
  EXPECT_NEAR(elbow.torque[0], mass * kG * (kFore + 0.1), 1e-8);
  Motion m = static_motion(s, 0, rot(-kPi / 2, Vec3::UnitX()));  // upper arm forward (−Z), horizontal
  for (auto& locals : m.locals) locals[1].topLeftCorner<3, 3>() = rot(-kPi / 2, Vec3::UnitX()).toRotationMatrix();  // forearm up
  const JointTorque shoulder = joint_torque(s, {0, 1, 2, 3}, no_segments(4), 0, {{mass, 3}}, m);
  // The fingertip sits straight above the elbow: lever kUpper; the shoulder turned about −X, and holding the load up is along that sense.
  EXPECT_NEAR(std::abs(shoulder.torque[0]), mass * kG * kUpper, 1e-8);
  EXPECT_GT(shoulder.torque[0], 0.0);
  EXPECT_THROW(joint_torque(s, {0, 1, 2, 3}, no_segments(4), 1, {{mass, 0}}, m), Error);  // the shoulder is not in the elbow's chain
  EXPECT_THROW(joint_torque(s, {0, 1, 2, 3}, no_segments(4), 1, {{-1.0, 3}}, m), Error);
}

TEST(InverseDynamics, SmoothingDoesNotBiasConstantAcceleration) {
  // The pivot accelerates horizontally at a constant 3 m/s², the bob hangs l below: τ_z = m l a for
  // every smoothing width, at every frame including the ends; on an uneven time grid too.
  const double l = 0.4, mass = 2.0, accel = 3.0;
  const Skeleton s = chain({transform(Vec3(0, 1, 0)), transform(Vec3(0, -l, 0))});
  Motion motion;
  for (int k = 0; k < 40; ++k) {
    const double t = k / 30.0 + 0.004 * std::sin(k * 1.7);
    motion.times.push_back(t);
    std::vector<Mat4> locals = s.rest_local;
    locals[0].topRightCorner<3, 1>() = Vec3(0.5 * accel * t * t - 0.2 * t, 1, 0);
    motion.locals.push_back(locals);
  }
  for (const int h : {0, 1, 2, 5}) {
    DynamicsOptions o;
    o.smoothing_half_width = h;
    o.axis = Vec3::UnitZ();
    const JointTorque t = joint_torque(s, {0, 1}, no_segments(2), 0, {{mass, 1}}, motion, o);
    for (size_t k = 0; k < t.torque.size(); ++k) EXPECT_NEAR(t.torque[k], mass * l * accel, 1e-9) << "h " << h << " frame " << k;
  }
}

TEST(MotionDerivatives, QuadraticIsExact) {
  const std::vector<double> times = {0.0, 0.1, 0.25, 0.3, 0.45, 0.5, 0.7};
  std::vector<Vec3> values;
  for (const double t : times) values.emplace_back(1 + 2 * t - 3 * t * t, -t * t, 4.0);
  for (size_t k = 0; k < times.size(); ++k) {
    size_t first = 0, size = 0;
    dynamics::derivative_window(k, times.size(), 2, first, size);
    EXPECT_EQ(size, 5u);
    const dynamics::Derivatives d = dynamics::local_polynomial_derivatives(times, values.data() + first, first, size, k);
    EXPECT_NEAR(d.first.x(), 2 - 6 * times[k], 1e-9);
    EXPECT_NEAR(d.second.x(), -6, 1e-9);
    EXPECT_NEAR(d.second.y(), -2, 1e-9);
    EXPECT_NEAR(d.first.z(), 0, 1e-9);
  }
}

TEST(InverseDynamics, RefusesTooFewFrames) {
  const Skeleton s = arm();
  Motion m = static_motion(s, 1, Quat::Identity(), 2);
  EXPECT_THROW(joint_torque(s, {0, 1, 2}, no_segments(3), 1, {}, m), Error);
  m = static_motion(s, 1, Quat::Identity(), 4);
  m.times[2] = m.times[1];
  EXPECT_THROW(joint_torque(s, {0, 1, 2}, no_segments(3), 1, {}, m), Error);
}

TEST(TorqueTrack, AddsThenReplacesThePointerChannel) {
  AssetDocument doc;
  doc.json = ojson::parse(R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":0}],"bufferViews":[],"accessors":[],
    "animations":[{"name":"curl","channels":[{"sampler":0,"target":{"node":2,"path":"rotation"}}],"samplers":[{"input":0,"output":1}]}]})");
  const std::string p = dynamics::torque_value_pointer(0, -1);
  EXPECT_EQ(p, "/nodes/0/extensions/TSK_torque_skinning/torque/value");
  EXPECT_EQ(dynamics::torque_value_pointer(3, 1), "/nodes/3/extensions/TSK_torque_skinning/torques/1/value");
  EXPECT_FALSE(dynamics::write_torque_track(doc, "a.glb", 0, p, {0.0, 0.5, 1.0}, {1.0, 2.0, 3.0}));
  const ojson& anim = doc.json["animations"][0];
  ASSERT_EQ(anim["channels"].size(), 2u);
  EXPECT_EQ(anim["channels"][1]["target"]["extensions"]["KHR_animation_pointer"]["pointer"], p);
  EXPECT_EQ(anim["channels"][1]["target"]["path"], "pointer");
  EXPECT_FALSE(anim["channels"][1]["target"].contains("node"));
  EXPECT_EQ(anim["samplers"][1]["interpolation"], "LINEAR");
  const int input = anim["samplers"][1]["input"];
  EXPECT_EQ(doc.json["accessors"][input]["count"], 3);
  EXPECT_EQ(doc.json["accessors"][input]["max"][0], 1.0);
  EXPECT_EQ(doc.json["extensionsUsed"], ojson::array({"KHR_animation_pointer"}));
  EXPECT_FALSE(doc.json.contains("extensionsRequired"));
  EXPECT_TRUE(dynamics::write_torque_track(doc, "a.glb", 0, p, {0.0, 1.0}, {5.0, 6.0}));
  EXPECT_EQ(doc.json["animations"][0]["channels"].size(), 2u);
  EXPECT_EQ(doc.json["animations"][0]["samplers"].size(), 2u);
  EXPECT_EQ(doc.json["accessors"][doc.json["animations"][0]["samplers"][1]["input"].get<int>()]["count"], 2);
  EXPECT_EQ(doc.json["extensionsUsed"].size(), 1u);
  EXPECT_THROW(dynamics::write_torque_track(doc, "a.glb", 1, p, {0.0, 1.0}, {5.0, 6.0}), Error);
  EXPECT_THROW(dynamics::write_torque_track(doc, "a.glb", 0, p, {0.0, 0.0}, {5.0, 6.0}), Error);
}

}  // namespace
}  // namespace tsk
