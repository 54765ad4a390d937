// Writes a clip's torque track: a KHR_animation_pointer channel on the extension's `value`
// (schemas/README.md, "Animating the torque"), its sampler (LINEAR) and two accessors appended to
// buffer 0; every other byte of the document is left as it was.
#pragma once
#include <string>
#include <vector>

#include "io/asset_document.h"

namespace tsk::dynamics {

// "/nodes/N/extensions/TSK_torque_skinning/torque/value" (channel < 0: layout version 1) or
// ".../torques/K/value" (layout version 2, channel K).
std::string torque_value_pointer(int node, int channel);

// Adds (or replaces: an existing channel of this clip with the same pointer) the track of `values` at
// `times` (strictly increasing after rounding to float32) to animation `clip` of `doc`, and lists
// KHR_animation_pointer in extensionsUsed. Returns true when a track was replaced (its old accessors
// stay in the file, unreferenced). Throws tsk::Error naming `file` and the JSON pointer when the
// animation is not an object with channel and sampler arrays.
bool write_torque_track(AssetDocument& doc, const std::string& file, size_t clip, const std::string& pointer,
                        const std::vector<double>& times, const std::vector<double>& values);

}  // namespace tsk::dynamics
