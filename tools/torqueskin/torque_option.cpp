#include "torque_option.h"

#include <cmath>
#include <cstdlib>
#include <optional>

#include "exit_status.h"

namespace tsk::cli {

namespace {

// A finite number spelled as the whole of `text`.
bool finite_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(value);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return parts;
    start = comma + 1;
  }
}

// A channel's name on the command line: its joint's node name, or its index when unnamed.
std::string channel_name(const Skeleton& skeleton, int node) {
  return skeleton.name[static_cast<size_t>(node)].empty() ? std::to_string(node) : skeleton.name[static_cast<size_t>(node)];
}

}  // namespace

std::string check_torque_option(const std::string& text) {
  double value;
  if (finite_number(text, value)) return {};
  if (text.find('=') == std::string::npos)
    return "needs a finite number, or JOINT=VALUE[,JOINT=VALUE...] for a model with several torque channels (got '" + text + "')";
  std::vector<std::string> seen;
  for (const std::string& part : split_commas(text)) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos || eq == 0) return "each entry must be JOINT=VALUE (got '" + part + "')";
    const std::string name = part.substr(0, eq);
    if (!finite_number(part.substr(eq + 1), value))
      return "the torque of '" + name + "' must be a finite number (got '" + part.substr(eq + 1) + "')";
    for (const std::string& s : seen)
      if (s == name) return "channel '" + name + "' is given twice";
    seen.push_back(name);
  }
  return {};
}

TorqueOption parse_torque_option(const std::string& text) {
  TorqueOption o;
  if (finite_number(text, o.value)) {
    o.bare = true;
    return o;
  }
  for (const std::string& part : split_commas(text)) {
    const size_t eq = part.find('=');
    o.named.emplace_back(part.substr(0, eq), std::strtod(part.c_str() + eq + 1, nullptr));
  }
  return o;
}

std::vector<double> resolve_torques(const TorqueOption& option, const TorqueModel& model, const Skeleton& skeleton,
                                    std::vector<std::string>& warnings, const ClipSample* clip) {
  struct Channel {
    int node;
    double min, max;
    std::optional<double> value;
  };
  std::vector<Channel> channels;
  if (model.several_channels())
    for (const TorqueChannel& c : model.channels) channels.push_back({c.node, c.min, c.max, c.value});
  else
    channels.push_back({model.torque_node, model.torque_min, model.torque_max, model.torque_value});
  std::string list;
  for (const Channel& c : channels) list += (list.empty() ? "" : ", ") + channel_name(skeleton, c.node);
  std::vector<double> torques(channels.size());
  std::vector<bool> given(channels.size(), false);
  if (option.bare) {
    if (channels.size() > 1)
      throw FileError("--torque: the model has " + std::to_string(channels.size()) + " torque channels (" + list +
                      "); give one value per channel as JOINT=VALUE,JOINT=VALUE");
    torques[0] = option.value;
    given[0] = true;
  }
  for (const auto& [name, value] : option.named) {
    size_t k = 0;
    while (k < channels.size() && channel_name(skeleton, channels[k].node) != name && std::to_string(channels[k].node) != name) ++k;
    if (k == channels.size()) throw FileError("--torque: '" + name + "' is not a torque channel of the model; its channels are " + list);
    torques[k] = value;
    given[k] = true;
  }
  for (size_t k = 0; k < channels.size(); ++k) {
    const std::string name = channel_name(skeleton, channels[k].node);
    if (!given[k] && clip && k < clip->torques.size() && clip->torque_animated[k]) {
      torques[k] = clip->torques[k];  // the clip's keys were checked against the range at load
    } else if (!given[k]) {
      const std::string why = clip ? "' is neither given by --torque nor animated by the clip" : "' not given";
      if (channels[k].value) {
        torques[k] = *channels[k].value;
        warnings.push_back("--torque: channel '" + name + why + "; it takes its value " + readable_number(*channels[k].value));
      } else {
        torques[k] = channels[k].min;
        warnings.push_back("--torque: channel '" + name + why + "; it takes its minimum " + readable_number(channels[k].min));
      }
    } else if (torques[k] < channels[k].min || torques[k] > channels[k].max) {
      warnings.push_back("torque " + readable_number(torques[k]) + (channels.size() > 1 ? " of channel '" + name + "'" : std::string()) +
                         " is outside the trained range [" + readable_number(channels[k].min) + ", " + readable_number(channels[k].max) +
                         "]; the blend functions clamp it");
    }
  }
  return torques;
}

}  // namespace tsk::cli
