// The torque settings of a preview sheet, one per panel, with the lines that label them.
//
// `--torques` (each occurrence one or more panels):
//   one-channel model:  numbers, `min` or `max`, separated by `,` or `;` (the list of old: 0,60,120);
//   several channels:   `min` (every channel at its minimum), `max` (every one at its maximum) or
//                       `JOINT=V[,JOINT=V...]` as `pose --torque` takes it (the channels left out at
//                       their minimum), separated by `;`.
// Without it: the trained range's minimum, middle and maximum (one channel), or every channel at its
// minimum, every one at its maximum and one side loaded (several channels).
#pragma once
#include <torqueskin/model.h>
#include <torqueskin/skeleton.h>

#include <string>
#include <vector>

namespace tsk::cli {

constexpr size_t kMaxPreviewPanels = 16;  // a sheet of 16 panels is 4096 px wide; more is a slow unreadable strip

struct TorquePanel {
  std::vector<double> torques;     // one per channel of the model (model.channel_count())
  std::vector<std::string> label;  // lines above the panel
};

// Throws tsk::Error naming the option, the panel (its number and text) and what to give instead;
// `warnings` gets a line per named torque outside its channel's trained range.
std::vector<TorquePanel> torque_panels(const std::vector<std::string>& option, const TorqueModel& model, const Skeleton& skeleton,
                                       std::vector<std::string>& warnings);

// The label of a one-channel torque ("torque 60 N*m", %g with `significant` digits), as the
// one-channel sheets always drew it.
std::string torque_label(double torque, const std::string& unit, int significant = 6);

// A channel's name: its joint's node name, or its node index for an unnamed joint.
std::string channel_joint_name(const TorqueModel& model, const Skeleton& skeleton, size_t channel);

// One line per channel whose torque is above its minimum ("lowerarm_l 40 N*m", `significant` digits),
// at most `max_lines` (the rest summed up in a last line).
std::vector<std::string> loaded_channel_lines(const TorqueModel& model, const Skeleton& skeleton, const std::vector<double>& torques,
                                              size_t max_lines = 6, int significant = 6);

// The channels of "one side loaded": those whose joint names say left (`_l`, `.l`, `-l` at the end,
// or `left` anywhere, any case); when none does, the first half. `left` tells which rule applied.
std::vector<size_t> one_side_channels(const TorqueModel& model, const Skeleton& skeleton, bool& left);

}  // namespace tsk::cli
