// Per-example blend weights (the paper §III; objectives from docs/method.md §4).
#include "fit/blend_weights.h"
#include "model/rotation.h"

#include <gtest/gtest.h>

#include <random>

namespace tsk {
namespace {

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

Vec6 random_vec6(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec6 v;
  for (int c = 0; c < 6; ++c) v(c) = u(rng);
  return v;
}

Quat negated(const Quat& q) {
  Quat m = q;
  m.coeffs() = -q.coeffs();
  return m;
}

struct RotationSet {
  std::vector<Quat> rho_min, rho_max;
  std::vector<double> area;
};

// Random per-triangle min/max rotations up to ~60° apart, with random quaternion signs (so about
// half the pairs lie on opposite hemispheres) and random areas.
RotationSet random_rotation_set(std::mt19937& rng, int triangles) {
  RotationSet set;
  std::uniform_real_distribution<double> area(0.1, 2.0);
  std::bernoulli_distribution flip(0.5);
  for (int k = 0; k < triangles; ++k) {
    const Quat a = quat_exp(random_vec(rng, 2.0));
    const Quat b = a * quat_exp(random_vec(rng, 0.6));
    set.rho_min.push_back(flip(rng) ? negated(a) : a);
    set.rho_max.push_back(flip(rng) ? negated(b) : b);
    set.area.push_back(area(rng));
  }
  return set;
}

double rotation_objective(const RotationSet& set, const std::vector<Quat>& rho_i, double w) {
  double total = 0.0;
  for (size_t k = 0; k < set.area.size(); ++k) {
    const double angle = quat_angle(slerp_shortest(set.rho_min[k], set.rho_max[k], w), rho_i[k]);
    total += set.area[k] * angle * angle;
  }
  return total;
}

TEST(BlendWeights, RotationWeightRecoversSynthesisWeight) {
  std::mt19937 rng(1);
  const RotationSet set = random_rotation_set(rng, 40);
  std::bernoulli_distribution flip(0.5);
  for (const double w_true : {0.0, 0.3, 0.5, 0.77, 1.0, -0.4, 1.6}) {
    std::vector<Quat> rho_i;
    for (size_t k = 0; k < set.area.size(); ++k) {
      const Quat q = slerp_shortest(set.rho_min[k], set.rho_max[k], w_true);
      rho_i.push_back(flip(rng) ? negated(q) : q);  // the example's sign must not matter either
    }
    EXPECT_NEAR(fit_rotation_blend_weight(set.rho_min, set.rho_max, rho_i, set.area), w_true, 1e-8) << "w_true " << w_true;
  }
}

TEST(BlendWeights, RotationWeightMinimisesNoisyObjective) {
  std::mt19937 rng(2);
  const RotationSet set = random_rotation_set(rng, 60);
  std::vector<Quat> rho_i;
  for (size_t k = 0; k < set.area.size(); ++k) {
    rho_i.push_back(slerp_shortest(set.rho_min[k], set.rho_max[k], 0.62) * quat_exp(random_vec(rng, 0.1)));
  }
  const double w = fit_rotation_blend_weight(set.rho_min, set.rho_max, rho_i, set.area);
  EXPECT_NEAR(w, 0.62, 0.1);
  const double at_w = rotation_objective(set, rho_i, w);
  for (const double step : {1e-4, 1e-3, 1e-2, 1e-1}) {
    EXPECT_LE(at_w, rotation_objective(set, rho_i, w + step)) << "step " << step;
    EXPECT_LE(at_w, rotation_objective(set, rho_i, w - step)) << "step " << step;
  }
}

TEST(BlendWeights, RotationWeightIgnoresZeroAreaTriangles) {
  std::mt19937 rng(3);
  RotationSet set = random_rotation_set(rng, 20);
  std::vector<Quat> rho_i;
  for (size_t k = 0; k < set.area.size(); ++k) rho_i.push_back(slerp_shortest(set.rho_min[k], set.rho_max[k], 0.25));
  // A degenerate triangle that disagrees wildly: with zero area it must not move the weight.
  set.rho_min.push_back(Quat::Identity());
  set.rho_max.push_back(quat_exp(Vec3(1.0, 0, 0)));
  set.area.push_back(0.0);
  rho_i.push_back(quat_exp(Vec3(0, 0, 2.5)));
  EXPECT_NEAR(fit_rotation_blend_weight(set.rho_min, set.rho_max, rho_i, set.area), 0.25, 1e-8);
}

TEST(BlendWeights, RotationWeightWithoutInformationIsZero) {
  std::mt19937 rng(4);
  std::vector<Quat> same, target;
  for (int k = 0; k < 5; ++k) {
    same.push_back(quat_exp(random_vec(rng, 1.0)));
    target.push_back(quat_exp(random_vec(rng, 1.0)));
  }
  std::vector<Quat> same_negated;
  for (const Quat& q : same) same_negated.push_back(negated(q));
  const std::vector<double> area(5, 1.0);
  EXPECT_EQ(fit_rotation_blend_weight(same, same_negated, target, area), 0.0);
}

TEST(BlendWeights, RotationWeightIsDeterministic) {
  std::mt19937 rng(5);
  const RotationSet set = random_rotation_set(rng, 30);
  std::vector<Quat> rho_i;
  for (size_t k = 0; k < set.area.size(); ++k) {
    rho_i.push_back(slerp_shortest(set.rho_min[k], set.rho_max[k], 0.4) * quat_exp(random_vec(rng, 0.2)));
  }
  const double first = fit_rotation_blend_weight(set.rho_min, set.rho_max, rho_i, set.area);
  EXPECT_EQ(fit_rotation_blend_weight(set.rho_min, set.rho_max, rho_i, set.area), first);
}

TEST(BlendWeights, ScaleWeightMatchesClosedForm) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> area(0.1, 2.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec6> s_min, s_max, s_i;
    std::vector<double> a;
    for (int k = 0; k < 50; ++k) {
      s_min.push_back(random_vec6(rng, 1.0));
      s_max.push_back(s_min.back() + random_vec6(rng, 0.3));
      s_i.push_back(random_vec6(rng, 1.0));  // unrelated: the weight is a genuine least-squares compromise
      a.push_back(area(rng));
    }
    const double closed = scale_blend_weight_closed_form(s_min, s_max, s_i, a);
    EXPECT_NEAR(fit_scale_blend_weight(s_min, s_max, s_i, a), closed, 1e-9 * std::max(1.0, std::abs(closed)));
  }
}

TEST(BlendWeights, ScaleWeightRecoversSynthesisWeight) {
  std::mt19937 rng(7);
  std::vector<Vec6> s_min, s_max;
  std::vector<double> a;
  for (int k = 0; k < 30; ++k) {
    s_min.push_back(random_vec6(rng, 1.0));
    s_max.push_back(s_min.back() + random_vec6(rng, 0.3));
    a.push_back(0.5 + 0.1 * k);
  }
  for (const double w_true : {0.0, 0.35, 1.0, -0.5, 1.8}) {
    std::vector<Vec6> s_i;
    for (int k = 0; k < 30; ++k) s_i.push_back((1.0 - w_true) * s_min[k] + w_true * s_max[k]);
    EXPECT_NEAR(fit_scale_blend_weight(s_min, s_max, s_i, a), w_true, 1e-10);
    EXPECT_NEAR(scale_blend_weight_closed_form(s_min, s_max, s_i, a), w_true, 1e-12);
  }
}

TEST(BlendWeights, ScaleWeightAreaWeighting) {
  // Two triangles asking for w = 0 and w = 1; the weight lands at the area-weighted compromise.
  const std::vector<Vec6> s_min = {Vec6::Zero(), Vec6::Zero()};
  const std::vector<Vec6> s_max = {Vec6::Ones(), Vec6::Ones()};
  const std::vector<Vec6> s_i = {Vec6::Zero(), Vec6::Ones()};
  const std::vector<double> area = {3.0, 1.0};
  EXPECT_NEAR(scale_blend_weight_closed_form(s_min, s_max, s_i, area), 0.25, 1e-15);
  EXPECT_NEAR(fit_scale_blend_weight(s_min, s_max, s_i, area), 0.25, 1e-12);
}

TEST(BlendWeights, ScaleWeightWithoutInformationIsZero) {
  const std::vector<Vec6> s(3, Vec6::Ones());
  const std::vector<Vec6> target(3, Vec6::Zero());
  const std::vector<double> area(3, 1.0);
  EXPECT_EQ(fit_scale_blend_weight(s, s, target, area), 0.0);
  EXPECT_EQ(scale_blend_weight_closed_form(s, s, target, area), 0.0);
}

TEST(BlendWeights, InvalidInputsThrow) {
  const std::vector<Vec6> s(3, Vec6::Ones());
  EXPECT_THROW(fit_scale_blend_weight(s, s, s, std::vector<double>(2, 1.0)), Error);
  EXPECT_THROW(fit_scale_blend_weight(s, s, s, {1.0, -1.0, 1.0}), Error);
  const std::vector<Quat> q(2, Quat::Identity());
  EXPECT_THROW(fit_rotation_blend_weight(q, q, std::vector<Quat>(3, Quat::Identity()), {1.0, 1.0}), Error);
}

}  // namespace
}  // namespace tsk
