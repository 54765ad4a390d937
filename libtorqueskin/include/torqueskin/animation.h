// The animations of a fitted asset, sampled as torqueskin evaluates them: each glTF animation is a
// clip whose node TRS channels move the joints and whose KHR_animation_pointer channels
// (/nodes/N/extensions/TSK_torque_skinning/torque/value, or .../torques/K/value for layout version 2)
// drive the torque (schemas/README.md "Animating the torque").
//
// Inputs: a FittedAsset from load_fitted_asset (fitted_asset.h), which has read and checked every clip
// (a clip the loader refused never gets here). Outputs: per clip its name and time range; at a time,
// one local transform per skeleton node (as Evaluator::evaluate takes) and one torque per model channel.
#pragma once
#include <torqueskin/fitted_asset.h>
#include <torqueskin/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace tsk {

struct ClipInfo {
  std::string name;           // as the file has it ("" when unnamed)
  size_t index = 0;           // its index in the asset's animations
  double start = 0, end = 0;  // seconds: its earliest and latest key
};
std::vector<ClipInfo> list_clips(const FittedAsset& asset);

// By name, or by decimal index; throws tsk::Error naming the file and listing the clips.
size_t find_clip(const FittedAsset& asset, const std::string& name_or_index);

struct ClipSample {
  std::vector<Mat4> locals;           // one per skeleton node (as Evaluator::evaluate takes); un-animated nodes at rest
  std::vector<double> torques;        // one per model channel (model.channel_count()); un-animated: `value`, else min
  std::vector<bool> torque_animated;  // per channel: a pointer channel of this clip drives it
};

// glTF interpolation (STEP, LINEAR, CUBICSPLINE; rotations slerped and normalised); t clamped to the
// clip's range. Throws tsk::Error for a clip index out of range or a time that is not finite.
ClipSample sample_clip(const FittedAsset& asset, size_t clip, double time);

}  // namespace tsk
