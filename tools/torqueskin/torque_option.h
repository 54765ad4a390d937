// --torque for pose: a bare number (a one-channel model) or `JOINT=VALUE[,JOINT=VALUE...]`, one value
// per torque channel named by its joint (node name, or node index for unnamed rigs). A channel left
// out takes the clip's torque when `pose --animation` animates it, else its `value` (the extension's
// current torque), else its minimum (said on stderr); an unknown name is an error listing the channels.
#pragma once
#include <torqueskin/animation.h>
#include <torqueskin/model.h>
#include <torqueskin/skeleton.h>

#include <string>
#include <utility>
#include <vector>

namespace tsk::cli {

struct TorqueOption {
  bool bare = false;  // a single number without a name
  double value = 0.0;
  std::vector<std::pair<std::string, double>> named;  // in the order given
};

// The syntax only (checked before any work, CLI11's validator): empty string when `text` is valid,
// else what is wrong. Values must be finite numbers; a name may not repeat.
std::string check_torque_option(const std::string& text);
TorqueOption parse_torque_option(const std::string& text);  // text already checked

// One torque per channel of `model` (model.channel_count(), in its order). Throws tsk::Error
// (reported as a bad option, exit 2) for a bare number on a several-channel model or an unknown
// channel name; `warnings` gets a line per channel left at its value or minimum and per value outside
// its range. `clip` (may be null): a clip sampled at the frame's time, whose animated channels
// take its torque unless the option names them.
std::vector<double> resolve_torques(const TorqueOption& option, const TorqueModel& model, const Skeleton& skeleton,
                                    std::vector<std::string>& warnings, const ClipSample* clip = nullptr);

}  // namespace tsk::cli
