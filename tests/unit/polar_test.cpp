// Polar decomposition and rotation parameterisations (docs/method.md §2).
#include "fit/polar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tsk {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

void expect_valid_polar(const Mat3& D, double tol) {
  Mat3 R, S;
  polar_decompose(D, R, S);
  EXPECT_LT((R * S - D).norm(), tol * std::max(1.0, D.norm())) << "D =\n" << D;
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12) << "D =\n" << D;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << "D =\n" << D;
  EXPECT_EQ(S, S.transpose()) << "D =\n" << D;
}

TEST(Polar, RandomMatrices) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    Mat3 D;
    for (int i = 0; i < 9; ++i) D(i) = u(rng);
    expect_valid_polar(D, 1e-12);
  }
}

TEST(Polar, PositiveDeterminantGivesPositiveDefiniteS) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 Q = rotation_exp(random_unit(rng) * 2.0);
    Mat3 B;
    for (int i = 0; i < 9; ++i) B(i) = u(rng);
    const Mat3 S0 = Mat3::Identity() + 0.5 * (B + B.transpose());  // SPD
    Mat3 R, S;
    polar_decompose(Q * S0, R, S);
    EXPECT_LT((R - Q).norm(), 1e-10);
    EXPECT_LT((S - S0).norm(), 1e-10);
  }
}

TEST(Polar, ReflectionKeepsProperRotation) {
  const Mat3 mirror = Vec3(1, 1, -1).asDiagonal();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 D = rotation_exp(random_unit(rng)) * mirror * Vec3(1.0, 2.0, 0.5).asDiagonal();
    ASSERT_LT(D.determinant(), 0.0);
    expect_valid_polar(D, 1e-12);
    Mat3 R, S;
    polar_decompose(D, R, S);
    EXPECT_LT(S.determinant(), 0.0);  // the reflection moved into S
  }
}

TEST(Polar, NearSingularAndSingular) {
  std::mt19937 rng(4);
  for (const double smallest : {1e-9, 1e-15, 0.0, -1e-9}) {
    const Mat3 D =
        rotation_exp(random_unit(rng)) * Vec3(1.5, 0.7, smallest).asDiagonal() * rotation_exp(random_unit(rng) * 0.8).transpose();
    expect_valid_polar(D, 1e-12);
  }
  expect_valid_polar(Mat3::Zero(), 1e-12);
}

TEST(Polar, PackUnpackRoundTrip) {
  Mat3 S;
  S << 1, 4, 5, 4, 2, 6, 5, 6, 3;
  const Vec6 s = pack_symmetric(S);
  Vec6 expected;
  expected << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(s, expected);
  EXPECT_EQ(unpack_symmetric(s), S);
}

TEST(Polar, ExpMatchesAngleAxis) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 axis = random_unit(rng);
    const double a = angle(rng);
    const Mat3 expected = Eigen::AngleAxisd(a, axis).toRotationMatrix();
    EXPECT_LT((rotation_exp(a * axis) - expected).norm(), 1e-14);
    EXPECT_LT((quat_exp(a * axis).toRotationMatrix() - expected).norm(), 1e-14);
    EXPECT_NEAR(quat_exp(a * axis).norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(rotation_exp(Vec3::Zero()), Mat3::Identity());
}

TEST(Polar, LogExpRoundTripRandomAngles) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 r = angle(rng) * random_unit(rng);
    EXPECT_LT((rotation_log(rotation_exp(r)) - r).norm(), 1e-12) << "r = " << r.transpose();
  }
}

TEST(Polar, LogExpRoundTripTinyAngles) {
  std::mt19937 rng(7);
  for (const double a : {0.0, 1e-300, 1e-16, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3}) {
    const Vec3 r = a * random_unit(rng);
    const Vec3 back = rotation_log(rotation_exp(r));
    // Relative accuracy, not just absolute: the axis must survive at tiny angles.
    EXPECT_LE((back - r).norm(), 1e-9 * a + 1e-300) << "angle " << a;
  }
  EXPECT_EQ(rotation_log(Mat3::Identity()), Vec3::Zero());
}

TEST(Polar, LogNearPi) {
  std::mt19937 rng(8);
  for (const double eps : {0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Vec3 axis = random_unit(rng);
      const double a = kPi - eps;
      const Mat3 R = Eigen::AngleAxisd(a, axis).toRotationMatrix();
      const Vec3 r = rotation_log(R);
      EXPECT_NEAR(r.norm(), a, 1e-7) << "eps " << eps;
      EXPECT_LE(r.norm(), kPi + 1e-12);
      // At exactly π the axis sign is arbitrary (both are the same rotation); otherwise it is fixed.
      EXPECT_LT((rotation_exp(r) - R).norm(), 1e-7) << "eps " << eps;
      if (eps >= 1e-5) {
        EXPECT_LT((r - a * axis).norm(), 1e-7) << "eps " << eps;
      }
    }
  }
}

TEST(Polar, LogOfSlightlyNonOrthonormalMatrix) {
  // Products of many rotations drift; the log must still give the nearby rotation.
  const Vec3 r(0.3, -1.2, 0.4);
  const Mat3 R = rotation_exp(r) * (1.0 + 1e-10);
  EXPECT_LT((rotation_log(R) - r).norm(), 1e-9);
}

TEST(Polar, SlerpEndpointsMidpointAndExtrapolation) {
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const Quat a = quat_exp(0.2 * axis);
  const Quat b = quat_exp(1.0 * axis);
  EXPECT_NEAR(quat_angle(slerp_shortest(a, b, 0.0), a), 0.0, 1e-12);
  EXPECT_NEAR(quat_angle(slerp_shortest(a, b, 1.0), b), 0.0, 1e-12);
  for (const double t : {0.25, 0.5, -0.5, 1.5, 2.0}) {
    const Quat q = slerp_shortest(a, b, t);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_LT((rotation_log(q.toRotationMatrix()) - (0.2 + 0.8 * t) * axis).norm(), 1e-12) << "t " << t;
  }
}

TEST(Polar, SlerpTakesShorterArcForNegatedQuaternion) {
  const Vec3 axis = Vec3(-1, 0.5, 2).normalized();
  const Quat a = quat_exp(0.3 * axis);
  Quat b = quat_exp(1.1 * axis);
  b.coeffs() = -b.coeffs();  // same rotation, opposite hemisphere
  for (const double t : {0.0, 0.3, 0.5, 1.0, 1.4}) {
    const Quat q = slerp_shortest(a, b, t);
    EXPECT_NEAR(quat_angle(q, quat_exp((0.3 + 0.8 * t) * axis)), 0.0, 1e-12) << "t " << t;
  }
}

TEST(Polar, SlerpNearlyEqualFallsBackSmoothly) {
  const Quat a = quat_exp(Vec3(0.4, 0.1, -0.2));
  const Quat b = quat_exp(Vec3(0.4, 0.1, -0.2 + 1e-12));
  const Quat q = slerp_shortest(a, b, 0.5);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_LT(quat_angle(q, a), 1e-11);
  const Quat same = slerp_shortest(a, a, 3.0);
  EXPECT_NEAR(quat_angle(same, a), 0.0, 1e-15);
}

TEST(Polar, QuatAngle) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int trial = 0; trial < 100; ++trial) {
    const Quat a = quat_exp(random_unit(rng) * angle(rng));
    const double d = angle(rng);
    const Quat b = a * quat_exp(random_unit(rng) * d);
    EXPECT_NEAR(quat_angle(a, b), d, 1e-12);
    EXPECT_NEAR(quat_angle(b, a), d, 1e-12);
    Quat minus_b = b;
    minus_b.coeffs() = -b.coeffs();
    EXPECT_NEAR(quat_angle(a, minus_b), d, 1e-12);  // sign of the quaternion does not matter
  }
  // Tiny angles keep relative precision (acos of a dot product would return 0 or ~1e-8).
  const Quat a = quat_exp(Vec3(0.5, -0.3, 0.2));
  EXPECT_NEAR(quat_angle(a, a * quat_exp(Vec3(1e-10, 0, 0))), 1e-10, 1e-15);
}

}  // namespace
}  // namespace tsk
