// Per-example blend weights (Kim, Park & Jung, "Statistical Analysis of Parameters for
// Torque-Integrated Skinning", §III; objectives from docs/method.md §4), solved with Ceres.
#include "fit/blend_weights.h"

#include "model/rotation.h"

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace tsk {

namespace {

void check_inputs(const char* function, size_t n_min, size_t n_max, size_t n_i, const std::vector<double>& area) {
  if (n_max != n_min || n_i != n_min || area.size() != n_min) {
    throw Error(std::string(function) + ": the inputs disagree on the triangle count (min " + std::to_string(n_min) + ", max " +
                std::to_string(n_max) + ", example " + std::to_string(n_i) + ", areas " + std::to_string(area.size()) +
                "); pass one entry per triangle in each.");
  }
  for (size_t k = 0; k < area.size(); ++k) {
    if (!(area[k] >= 0.0) || !std::isfinite(area[k])) {
      throw Error(std::string(function) + ": triangle " + std::to_string(k) + " has area " + std::to_string(area[k]) +
                  "; areas must be finite and >= 0.");
    }
  }
}

// Fixed solver settings: one thread and no output, so the same inputs always give the same weight.
ceres::Solver::Options solver_options() {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  // Levenberg-Marquardt damps by diag(JᵀJ)/radius: a huge first radius makes the first step the plain
  // Gauss-Newton step, exact for the linear scale objective. (With the default radius the damped step
  // stops ~1e-8 short, and the cost, quadratic in the error, cannot resolve the rest in double
  // precision.) A rotation step that overshoots is rejected and the radius shrinks.
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.initial_trust_region_radius = 1e16;
  options.max_trust_region_radius = 1e16;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-15;
  options.parameter_tolerance = 1e-13;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

// Solves for the one weight w; `fn` and `what` (the inputs that may hold NaN) name a failure.
double solve_weight(ceres::Problem& problem, double& w, const char* fn, const char* what) {
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &problem, &summary);
  if (!summary.IsSolutionUsable() || !std::isfinite(w)) {
    throw Error(std::string(fn) + ": the solver failed (" + summary.message + "); check the example's " + what + " for NaN values.");
  }
  return w;
}

// Residual √a · log(conj(ρ_i) ⊗ slerp(ρ_min, ρ_max, w)): a 3-vector whose norm is √a times the angle
// between the slerped rotation and the example's, so its square is the per-triangle objective term.
// The log (not the angle itself) keeps the residual differentiable where the angle is 0.
struct RotationResidual {
  Vec4 a, b;         // ρ_min and ρ_max as (x, y, z, w), b already on a's hemisphere
  Vec4 target;       // ρ_i as (x, y, z, w)
  double phi = 0.0;  // angle between a and b as 4-vectors
  double weight = 0.0;

  template <typename T>
  bool operator()(const T* const w, T* residual) const {
    using std::atan2;
    using std::sin;
    using std::sqrt;
    std::array<T, 4> q;  // the same path as slerp_shortest
    const double sin_phi = std::sin(phi);
    if (sin_phi < 1e-9) {
      T norm_sq(0.0);
      for (int c = 0; c < 4; ++c) {
        q[c] = (T(1.0) - w[0]) * a(c) + w[0] * b(c);
        norm_sq += q[c] * q[c];
      }
      const T norm = sqrt(norm_sq);
      for (int c = 0; c < 4; ++c) q[c] /= norm;
    } else {
      const T ca = sin((T(1.0) - w[0]) * phi) / sin_phi;
      const T cb = sin(w[0] * phi) / sin_phi;
      for (int c = 0; c < 4; ++c) q[c] = ca * a(c) + cb * b(c);
    }
    // p = conj(target) ⊗ q (Hamilton product; storage order x, y, z, w).
    const double tx = -target(0), ty = -target(1), tz = -target(2), tw = target(3);
    T pw = tw * q[3] - tx * q[0] - ty * q[1] - tz * q[2];
    T px = tw * q[0] + tx * q[3] + ty * q[2] - tz * q[1];
    T py = tw * q[1] - tx * q[2] + ty * q[3] + tz * q[0];
    T pz = tw * q[2] + tx * q[1] - ty * q[0] + tz * q[3];
    if (pw < T(0.0)) {  // q and −q are the same rotation: measure the shorter way round
      pw = -pw;
      px = -px;
      py = -py;
      pz = -pz;
    }
    const T s_sq = px * px + py * py + pz * pz;
    T factor;  // angle / |v| with angle = 2·atan2(|v|, w)
    if (s_sq < T(1e-10)) {
      factor = T(2.0) / pw * (T(1.0) - s_sq / (T(3.0) * pw * pw));
    } else {
      const T s = sqrt(s_sq);
      factor = T(2.0) * atan2(s, pw) / s;
    }
    const double root = std::sqrt(weight);
    residual[0] = root * factor * px;
    residual[1] = root * factor * py;
    residual[2] = root * factor * pz;
    return true;
  }
};

// Residual √a · ((1−w) s_min + w s_max − s_i): linear in w.
struct ScaleResidual {
  Vec6 s_min, s_max, s_i;
  double weight = 0.0;

  template <typename T>
  bool operator()(const T* const w, T* residual) const {
    const double root = std::sqrt(weight);
    for (int c = 0; c < 6; ++c) residual[c] = root * ((T(1.0) - w[0]) * s_min(c) + w[0] * s_max(c) - s_i(c));
    return true;
  }
};

double rotation_objective(const std::vector<Quat>& rho_min, const std::vector<Quat>& rho_max, const std::vector<Quat>& rho_i,
                          const std::vector<double>& area, double w) {
  double total = 0.0;
  for (size_t k = 0; k < area.size(); ++k) {
    if (area[k] == 0.0) continue;
    const double angle = quat_angle(slerp_shortest(rho_min[k], rho_max[k], w), rho_i[k]);
    total += area[k] * angle * angle;
  }
  return total;
}

}  // namespace

double fit_rotation_blend_weight(const std::vector<Quat>& rho_min, const std::vector<Quat>& rho_max, const std::vector<Quat>& rho_i,
                                 const std::vector<double>& area) {
  check_inputs("fit_rotation_blend_weight", rho_min.size(), rho_max.size(), rho_i.size(), area);
  bool informative = false;
  for (size_t k = 0; k < area.size() && !informative; ++k) {
    informative = area[k] > 0.0 && quat_angle(rho_min[k], rho_max[k]) > 1e-12;
  }
  if (!informative) return 0.0;

  // The objective is not convex in w: start from the best of a few candidates.
  double w = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const double candidate : {0.0, 0.5, 1.0}) {
    const double value = rotation_objective(rho_min, rho_max, rho_i, area, candidate);
    if (value < best) {
      best = value;
      w = candidate;
    }
  }

  ceres::Problem problem;
  for (size_t k = 0; k < area.size(); ++k) {
    if (area[k] == 0.0) continue;
    auto* functor = new RotationResidual;
    functor->a = rho_min[k].normalized().coeffs();
    functor->b = rho_max[k].normalized().coeffs();
    if (functor->a.dot(functor->b) < 0.0) functor->b = -functor->b;  // shorter arc, fixed before solving
    functor->target = rho_i[k].normalized().coeffs();
    functor->phi = 2.0 * std::atan2((functor->a - functor->b).norm(), (functor->a + functor->b).norm());
    functor->weight = area[k];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RotationResidual, 3, 1>(functor), nullptr, &w);
  }
  return solve_weight(problem, w, "fit_rotation_blend_weight", "rotations");
}

double fit_scale_blend_weight(const std::vector<Vec6>& s_min, const std::vector<Vec6>& s_max, const std::vector<Vec6>& s_i,
                              const std::vector<double>& area) {
  check_inputs("fit_scale_blend_weight", s_min.size(), s_max.size(), s_i.size(), area);
  bool informative = false;
  for (size_t k = 0; k < area.size() && !informative; ++k) {
    informative = area[k] > 0.0 && s_min[k] != s_max[k];
  }
  if (!informative) return 0.0;

  double w = 0.0;
  ceres::Problem problem;
  for (size_t k = 0; k < area.size(); ++k) {
    if (area[k] == 0.0) continue;
    auto* functor = new ScaleResidual;
    functor->s_min = s_min[k];
    functor->s_max = s_max[k];
    functor->s_i = s_i[k];
    functor->weight = area[k];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScaleResidual, 6, 1>(functor), nullptr, &w);
  }
  return solve_weight(problem, w, "fit_scale_blend_weight", "scale/shear values");
}

double scale_blend_weight_closed_form(const std::vector<Vec6>& s_min, const std::vector<Vec6>& s_max, const std::vector<Vec6>& s_i,
                                      const std::vector<double>& area) {
  check_inputs("scale_blend_weight_closed_form", s_min.size(), s_max.size(), s_i.size(), area);
  double numerator = 0.0;
  double denominator = 0.0;
  for (size_t k = 0; k < area.size(); ++k) {
    const Vec6 delta = s_max[k] - s_min[k];
    numerator += area[k] * (s_i[k] - s_min[k]).dot(delta);
    denominator += area[k] * delta.squaredNorm();
  }
  return denominator > 0.0 ? numerator / denominator : 0.0;
}

}  // namespace tsk
