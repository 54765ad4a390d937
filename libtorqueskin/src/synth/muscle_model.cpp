#include "synth/muscle_model.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>

#include "synth/angles.h"

namespace tsk::synth {

namespace {

void check_angle(const MuscleParams& m, double phi) {
  // The sine moment-arm curve turns negative past 2 φp; a muscle's moment arm never does.
  if (!(phi >= 0.0 && phi <= 2.0 * m.phi_peak + 1e-12))
    throw Error("muscle model '" + m.name + "': flexion " + std::to_string(phi * 180.0 / kPi) + " deg is outside the model's range [0, " +
                std::to_string(2.0 * m.phi_peak * 180.0 / kPi) + "] deg");
}
}  // namespace

double moment_arm(const MuscleParams& m, double phi) {
  check_angle(m, phi);
  return m.r0 + m.r1 * std::sin(kPi * phi / (2.0 * m.phi_peak));
}

double excursion(const MuscleParams& m, double phi) {
  check_angle(m, phi);
  // Virtual work: dℓ/dφ = −r(φ) for a flexor, so the unit shortens by the integral of r.
  return m.r0 * phi + m.r1 * (2.0 * m.phi_peak / kPi) * (1.0 - std::cos(kPi * phi / (2.0 * m.phi_peak)));
}

double activation(const MuscleParams& m, double torque, double phi) {
  if (!(torque >= 0.0)) throw Error("muscle model '" + m.name + "': torque must be >= 0 N*m (got " + std::to_string(torque) + ")");
  const double force = torque / moment_arm(m, phi);
  return std::clamp(force / m.max_force, 0.0, 1.0);
}

double active_shortening(const MuscleParams& m, double a) {
  // The fibres shorten against a series-elastic tendon that is compliant at low force and stiffens:
  // shortening rises fast at low activation and saturates (normalised so εa(1) = εmax).
  return m.max_strain * (1.0 - std::exp(-a / m.toe)) / (1.0 - std::exp(-1.0 / m.toe));
}

BellyState belly_state(const MuscleParams& m, double phi, double torque) {
  BellyState s;
  s.activation = activation(m, torque, phi);
  const double passive = m.belly_length - m.excursion_share * excursion(m, phi);
  s.length = passive * (1.0 - active_shortening(m, s.activation));
  if (!(s.length > 0.0)) throw Error("muscle model '" + m.name + "': the belly's length is not positive at this pose");
  // A fusiform belly keeps its profile shape, so V ∝ ρ² ℓ: constant volume gives ρ ∝ ℓ^(-1/2).
  s.radius = m.belly_radius * std::sqrt(m.belly_length / s.length);
  return s;
}

double belly_profile(const MuscleParams& m, const BellyState& s, double u) {
  const double t = (u - m.belly_center) / s.length + 0.5;
  if (t <= 0.0 || t >= 1.0) return 0.0;
  // sin² has zero slope at both ends, so the skin offset stays smooth where the belly ends.
  const double sn = std::sin(kPi * t);
  return s.radius * sn * sn;
}

double belly_volume(const BellyState& s) { return 0.375 * kPi * s.radius * s.radius * s.length; }

double angular_falloff(const MuscleParams& m, double psi) {
  double d = std::remainder(psi - m.side_angle, 2.0 * kPi);  // wrapped to [−π, π]
  d = std::abs(d);
  if (d >= m.half_width) return 0.0;
  const double c = std::cos(kPi * d / (2.0 * m.half_width));
  return c * c;
}

double skin_offset(const MuscleParams& m, const BellyState& now, const BellyState& rest, double u, double psi) {
  const double w = angular_falloff(m, psi);
  if (w == 0.0) return 0.0;
  // The thickening (ρ − ρ0) drawn with the rest belly's profile: the skin lies on the belly's crest
  // over its rest footprint, and is not pulled in where the shortened belly's ends slid away.
  const double t = (u - m.belly_center) / rest.length + 0.5;
  if (t <= 0.0 || t >= 1.0) return 0.0;
  const double sn = std::sin(kPi * t);
  return (now.radius - rest.radius) * sn * sn * w;
}

}  // namespace tsk::synth
