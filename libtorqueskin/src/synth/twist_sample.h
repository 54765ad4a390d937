// The twist sample (`torqueskin synth twist`, samples/README.md "The twist sample"): a forearm whose
// wrist twists (pronation / supination about the forearm's long axis) while the elbow flexes under
// the arm's biceps. It is a limb of limb_samples.h (the same tube, weights, muscle model, dual-quaternion
// ground truth and files) with the end joint's blend spread over the forearm, so the DQS ground truth
// twists the skin gradually from elbow to wrist, where LBS of the same weights collapses (the
// "candy wrapper"): that collapse is what frees a large part of the mesh in the fit.
#pragma once
#include <string>
#include <vector>

#include "synth/limb_samples.h"

namespace tsk::synth {

constexpr double kMaxTwistDeg = 85.0;

// The forearm's definition: upper_arm (the root, 16 cm above the elbow) → elbow → wrist.
LimbDef twist_def();

// The wrist twist (deg) of an example at flexion fraction x ∈ [0, 1] of the range: 85° cos(3πx),
// which sweeps −85°..85° twice over the range, so twist and flexion are not collinear across the
// examples; `sign` −1 mirrors it (every second held-out example, off the training twists).
double twist_at(double x, double sign = 1.0);

// The plans of the arm and leg (plan_samples, plan_parent_heldout), each example given its twist.
SamplePlan plan_twist_samples(const LimbDef& def, int angles, int torques);
std::vector<ExampleSpec> plan_twist_parent_heldout(const LimbDef& def);

}  // namespace tsk::synth
