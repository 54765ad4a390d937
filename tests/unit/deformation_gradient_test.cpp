// Deformation gradients (Sumner & Popović 2004 §3): D maps rest edges to deformed edges, a rigid
// motion gives its rotation, and the scaled normal column makes uniform scale c give c·I.
#include "model/deformation_gradient.h"
#include "model/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tsk {
namespace {

Vec3 random_vec(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

TEST(DeformationGradient, FrameColumnsAreEdgesAndScaledNormal) {
  const Vec3 v0(1, 2, 3), v1(3, 2, 3), v2(1, 5, 3);  // edges (2,0,0), (0,3,0): |n| = 6
  const Mat3 V = triangle_frame(v0, v1, v2);
  EXPECT_TRUE(V.col(0).isApprox(Vec3(2, 0, 0)));
  EXPECT_TRUE(V.col(1).isApprox(Vec3(0, 3, 0)));
  EXPECT_NEAR(V(2, 2), std::sqrt(6.0), 1e-14);
  EXPECT_NEAR(V.col(2).head<2>().norm(), 0.0, 1e-14);
}

TEST(DeformationGradient, DegenerateTriangleHasZeroNormalColumn) {
  const Mat3 V = triangle_frame(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2));
  EXPECT_EQ(V.col(2), Vec3::Zero());
  EXPECT_TRUE(V.col(0).isApprox(Vec3(1, 1, 1)));
}

TEST(DeformationGradient, MapsRestEdgesOntoDeformedEdges) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 x0 = random_vec(rng), x1 = random_vec(rng), x2 = random_vec(rng);
    const Vec3 y0 = random_vec(rng, 2.0), y1 = random_vec(rng, 2.0), y2 = random_vec(rng, 2.0);
    const Mat3 D = deformation_gradient(triangle_frame(x0, x1, x2).inverse(), y0, y1, y2);
    EXPECT_LT((D * (x1 - x0) - (y1 - y0)).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT((D * (x2 - x0) - (y2 - y0)).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(DeformationGradient, RigidMotionGivesItsRotation) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 Q = rotation_exp(random_vec(rng, 2.0));
    const Vec3 t = random_vec(rng, 5.0);
    const Vec3 x0 = random_vec(rng), x1 = random_vec(rng), x2 = random_vec(rng);
    const Mat3 D = deformation_gradient(triangle_frame(x0, x1, x2).inverse(), Q * x0 + t, Q * x1 + t, Q * x2 + t);
    EXPECT_LT((D - Q).norm(), 1e-9) << "trial " << trial;
    EXPECT_NEAR(D.determinant(), 1.0, 1e-9);
    EXPECT_LT((D.transpose() * D - Mat3::Identity()).norm(), 1e-9);
  }
}

TEST(DeformationGradient, UniformScaleGivesScaledIdentity) {
  // The normal column n/√|n| grows like an edge, so D = c·I (with the unit normal it would not be).
  const Vec3 x0(0.1, 0.2, 0.3), x1(1.0, -0.2, 0.5), x2(0.3, 0.9, -0.4);
  const double c = 2.5;
  const Mat3 D = deformation_gradient(triangle_frame(x0, x1, x2).inverse(), c * x0, c * x1, c * x2);
  EXPECT_LT((D - c * Mat3::Identity()).norm(), 1e-12);
}

TEST(DeformationGradient, IdentityForUndeformedTriangle) {
  const Vec3 x0(0, 0, 0), x1(1, 0, 0), x2(0.2, 0.7, 0.1);
  const Mat3 D = deformation_gradient(triangle_frame(x0, x1, x2).inverse(), x0, x1, x2);
  EXPECT_LT((D - Mat3::Identity()).norm(), 1e-14);
}

}  // namespace
}  // namespace tsk
