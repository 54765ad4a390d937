#include "preview_torque_panels.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "exit_status.h"
#include "torque_option.h"

namespace tsk::cli {

namespace {

struct Range {
  double min, max;
  std::string unit;
};

Range channel_range(const TorqueModel& m, size_t k) {
  if (!m.several_channels()) return {m.torque_min, m.torque_max, m.torque_unit};
  return {m.channels[k].min, m.channels[k].max, m.channels[k].unit};
}

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// `text` cut at any of `separators`, each piece trimmed (empty pieces kept, so they can be named).
std::vector<std::string> split(const std::string& text, const std::string& separators) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t at = text.find_first_of(separators, start);
    out.push_back(trimmed(text.substr(start, at == std::string::npos ? std::string::npos : at - start)));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string with_unit(double v, const std::string& unit, int significant = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g %s", significant, v, unit.c_str());
  return buf;
}

std::vector<double> all_at(const TorqueModel& m, bool maximum) {
  std::vector<double> t(m.channel_count());
  for (size_t k = 0; k < t.size(); ++k) t[k] = maximum ? channel_range(m, k).max : channel_range(m, k).min;
  return t;
}

// A one-channel model's panels: numbers, min or max, separated by commas or semicolons.
std::vector<TorquePanel> one_channel_panels(const std::vector<std::string>& option, const TorqueModel& m) {
  std::vector<TorquePanel> out;
  for (const std::string& occurrence : option)
    for (const std::string& item : split(occurrence, ",;")) {
      double v = 0.0;
      if (item == "min" || item == "max") {
        v = item == "min" ? m.torque_min : m.torque_max;
      } else {
        char* end = nullptr;
        v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(v))
          throw FileError("--torques: '" + item + "' is not a number (give a comma-separated list, e.g. 0,60,120, or min / max)");
      }
      out.push_back({{v}, {torque_label(v, m.torque_unit)}});
    }
  return out;
}

// A several-channel model's panel from its text (panel `number`, counted from 1, names it in errors).
TorquePanel several_channel_panel(const std::string& spec, size_t number, const TorqueModel& m, const Skeleton& skeleton,
                                  std::vector<std::string>& warnings) {
  const std::string where = "--torques: panel " + std::to_string(number) + " ('" + spec + "')";
  if (spec == "min") return {all_at(m, false), {"all at minimum"}};
  if (spec == "max") return {all_at(m, true), {"all at maximum"}};
  std::string list;
  for (size_t k = 0; k < m.channel_count(); ++k) list += (k ? ", " : "") + channel_joint_name(m, skeleton, k);
  if (spec.empty()) throw FileError(where + ": is empty; give min, max or JOINT=VALUE[,JOINT=VALUE...] (channels: " + list + ")");
  const std::string syntax = check_torque_option(spec);
  if (!syntax.empty()) throw FileError(where + ": " + syntax + "; or min / max (channels: " + list + ")");
  const TorqueOption parsed = parse_torque_option(spec);
  if (parsed.bare)
    throw FileError(where + ": the model has " + std::to_string(m.channel_count()) + " torque channels (" + list +
                    "); give JOINT=VALUE[,JOINT=VALUE...], min or max");
  std::vector<std::string> ignored;  // "left out, at its minimum": the label says which channels are loaded
  std::vector<double> torques;
  try {
    torques = resolve_torques(parsed, m, skeleton, ignored);
  } catch (const Error& e) {
    std::string why = e.what();
    if (why.rfind("--torque: ", 0) == 0) why = why.substr(10);
    throw FileError(where + ": " + why);
  }
  // The channels left out sit at their minimum (not at the asset's current `value`): a sheet compares settings.
  TorquePanel p{all_at(m, false), {}};
  for (const auto& [name, value] : parsed.named) {
    for (size_t k = 0; k < m.channel_count(); ++k) {
      if (channel_joint_name(m, skeleton, k) != name && std::to_string(m.channels[k].node) != name) continue;
      const Range r = channel_range(m, k);
      p.torques[k] = torques[k];
      p.label.push_back(channel_joint_name(m, skeleton, k) + " " + with_unit(value, r.unit));
      if (value < r.min || value > r.max)
        warnings.push_back(where + ": torque " + readable_number(value) + " of channel '" + name + "' is outside the trained range [" +
                           readable_number(r.min) + ", " + readable_number(r.max) + "]; the blend functions clamp it");
    }
  }
  if (parsed.named.size() < m.channel_count()) p.label.push_back("others at minimum");
  return p;
}

}  // namespace

std::string torque_label(double torque, const std::string& unit, int significant) {
  return "torque " + with_unit(torque, unit, significant);
}

std::string channel_joint_name(const TorqueModel& m, const Skeleton& skeleton, size_t k) {
  const int node = m.several_channels() ? m.channels[k].node : m.torque_node;
  const std::string& name = skeleton.name.at(static_cast<size_t>(node));
  return name.empty() ? std::to_string(node) : name;
}

std::vector<std::string> loaded_channel_lines(const TorqueModel& m, const Skeleton& skeleton, const std::vector<double>& torques,
                                              size_t max_lines, int significant) {
  std::vector<size_t> loaded;
  for (size_t k = 0; k < torques.size(); ++k)
    if (torques[k] > channel_range(m, k).min) loaded.push_back(k);
  std::vector<std::string> lines;
  for (size_t i = 0; i < loaded.size(); ++i) {
    if (loaded.size() > max_lines && i + 1 == max_lines) {
      lines.push_back("+" + std::to_string(loaded.size() - i) + " more channels loaded");
      break;
    }
    lines.push_back(channel_joint_name(m, skeleton, loaded[i]) + " " +
                    with_unit(torques[loaded[i]], channel_range(m, loaded[i]).unit, significant));
  }
  return lines;
}

std::vector<size_t> one_side_channels(const TorqueModel& m, const Skeleton& skeleton, bool& left) {
  std::vector<size_t> out;
  for (size_t k = 0; k < m.channel_count(); ++k) {
    const std::string n = lower(channel_joint_name(m, skeleton, k));
    if (ends_with(n, "_l") || ends_with(n, ".l") || ends_with(n, "-l") || n.find("left") != std::string::npos) out.push_back(k);
  }
  left = !out.empty();
  if (!left)
    for (size_t k = 0; k < std::max<size_t>(1, m.channel_count() / 2); ++k) out.push_back(k);
  return out;
}

std::vector<TorquePanel> torque_panels(const std::vector<std::string>& option, const TorqueModel& m, const Skeleton& skeleton,
                                       std::vector<std::string>& warnings) {
  std::vector<TorquePanel> out;
  if (option.empty()) {
    if (!m.several_channels()) {
      const double lo = m.torque_min, hi = m.torque_max;
      for (double t : {lo, 0.5 * (lo + hi), hi}) out.push_back({{t}, {torque_label(t, m.torque_unit)}});
      return out;
    }
    out.push_back({all_at(m, false), {"all at minimum"}});
    out.push_back({all_at(m, true), {"all at maximum"}});
    bool left = false;
    TorquePanel side{all_at(m, false), {}};
    for (size_t k : one_side_channels(m, skeleton, left)) side.torques[k] = channel_range(m, k).max;
    side.label.push_back(left ? "left side at maximum" : "first half at maximum");
    for (const std::string& l : loaded_channel_lines(m, skeleton, side.torques)) side.label.push_back(l);
    out.push_back(side);
    return out;
  }
  if (!m.several_channels()) {
    out = one_channel_panels(option, m);
  } else {
    for (const std::string& occurrence : option)
      for (const std::string& spec : split(occurrence, ";"))
        out.push_back(several_channel_panel(spec, out.size() + 1, m, skeleton, warnings));
  }
  if (out.empty()) throw FileError("--torques: the list is empty");
  if (out.size() > kMaxPreviewPanels)
    throw FileError("--torques: " + std::to_string(out.size()) + " panels; a sheet holds at most " + std::to_string(kMaxPreviewPanels) +
                    " panels: give fewer (or render several sheets)");
  return out;
}

}  // namespace tsk::cli
