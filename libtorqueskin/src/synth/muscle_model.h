// The muscle model behind the synthetic examples (samples/README.md, "Muscle model", has the
// equations with their physical reading). One fusiform muscle belly lies on the proximal bone of a
// limb and crosses the middle joint as a flexor (biceps brachii at the elbow, hamstrings at the knee):
//
//   moment arm       r(φ)  = r0 + r1 · sin(π φ / (2 φp))                  (m, 0 ≤ φ ≤ 2 φp)
//   excursion        E(φ)  = ∫0^φ r = r0 φ + r1 (2 φp / π)(1 − cos(π φ / (2 φp)))
//   activation       a     = clamp(τ / (r(φ) · Fmax), 0, 1)               (force = τ / r)
//   active strain    εa(a) = εmax (1 − exp(−a / a0)) / (1 − exp(−1 / a0))  (tendon toe region)
//   belly length     ℓ     = (ℓ0 − κ E(φ)) · (1 − εa(a))
//   belly radius     ρ     = ρ0 · sqrt(ℓ0 / ℓ)                              (volume preservation)
//   belly profile    b(u)  = ρ · sin²(π ((u − uc) / ℓ + 1/2))  for |u − uc| < ℓ / 2, else 0
//   belly volume     V     = ∫ π b² du = (3/8) π ρ² ℓ = (3/8) π ρ0² ℓ0   (constant)
//   skin offset      Δ(u, ψ) = (ρ − ρ0) · sin²(π ((u − uc) / ℓ0 + 1/2)) · cos²(π (ψ − ψc) / (2 ψw))
//                    for |u − uc| < ℓ0 / 2 and |ψ − ψc| < ψw, else 0
//
// φ is the flexion angle of the joint (rad, 0 at the rest pose), τ the torque on it (N·m), u the
// position along the limb axis (m from the root joint), ψ the direction around the limb. Δ is a
// radial offset of the rest-pose skin, applied before skinning: the skin over the belly rises by the
// belly's thickening, spread over the belly's rest footprint. The belly's shortening itself happens
// under the fascia (its tendons slide beneath the skin), so Δ ≥ 0 and grows monotonically with ρ.
#pragma once
#include <string>

namespace tsk::synth {

struct MuscleParams {
  std::string name;
  double r0 = 0, r1 = 0;       // moment arm at full extension and its rise to the peak, m
  double phi_peak = 0;         // φp: flexion (rad) where the moment arm peaks
  double max_force = 0;        // Fmax, N
  double max_strain = 0;       // εmax: belly shortening at full activation (isometric, tendon stretches)
  double toe = 0;              // a0: activation scale of the tendon's compliant toe region
  double excursion_share = 0;  // κ: share of the muscle–tendon excursion that the belly takes
  double belly_length = 0;     // ℓ0, m, at φ = 0 and a = 0
  double belly_radius = 0;     // ρ0, m
  double belly_center = 0;     // uc, m along the limb axis (the belly bunches towards its middle)
  double side_angle = 0;       // ψc, rad: direction of the belly's crest around the limb
  double half_width = 0;       // ψw, rad: angular half-width of the skin the belly lifts
};

// The belly at one (φ, τ): activation a, length ℓ (m), peak radius ρ (m).
struct BellyState {
  double activation = 0;
  double length = 0;
  double radius = 0;
};

// r(φ), m. Throws tsk::Error when φ is outside [0, 2 φp] (where the model is defined).
double moment_arm(const MuscleParams& m, double phi);
// E(φ) = ∫0^φ r(ψ) dψ, m: how much the muscle–tendon unit shortens when the joint flexes by φ.
double excursion(const MuscleParams& m, double phi);
// a = clamp(τ / (r(φ) Fmax), 0, 1). Throws tsk::Error for a negative torque (the muscle only pulls).
double activation(const MuscleParams& m, double torque, double phi);
// εa(a): concave in a, εa(0) = 0, εa(1) = εmax.
double active_shortening(const MuscleParams& m, double a);
// The belly at flexion φ (rad) carrying torque τ (N·m). Throws tsk::Error if the parameters make the
// belly's length non-positive.
BellyState belly_state(const MuscleParams& m, double phi, double torque);
// b(u): radius of the belly's cross-section at axial position u (m), 0 outside the (shortened) belly.
double belly_profile(const MuscleParams& m, const BellyState& s, double u);
// (3/8) π ρ² ℓ: the closed form of ∫ π b(u)² du.
double belly_volume(const BellyState& s);
// Weight of the skin direction ψ (rad) above the belly's crest: cos² falloff, C¹ at ±ψw.
double angular_falloff(const MuscleParams& m, double psi);
// Δ(u, ψ): radial skin offset (m) of the state `now` relative to the rest state `rest` (φ = 0, τ = 0).
double skin_offset(const MuscleParams& m, const BellyState& now, const BellyState& rest, double u, double psi);

}  // namespace tsk::synth
