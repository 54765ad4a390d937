#include "io/manifest.h"

#include <torqueskin/model.h>
#include <torqueskin/types.h>

#include "io/gltf_guard.h"
#include "util/json_message.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

namespace tsk {

namespace fs = std::filesystem;

namespace {

using Fail = std::function<void(const std::string& pointer, const std::string& what)>;

// {"joint", "min", "max", "unit"} at `ptr` (the one-channel "torque" or an entry of "torques").
ManifestChannel read_channel(const nlohmann::json& t, const std::string& ptr, const Fail& fail) {
  if (!t.is_object()) fail(ptr, "must be an object {\"joint\": ..., \"min\": ..., \"max\": ..., \"unit\": ...}");
  ManifestChannel c;
  if (!t.contains("joint")) fail(ptr + "/joint", "required: the torque joint's node name (or node index)");
  if (t["joint"].is_string() && !t["joint"].get<std::string>().empty())
    c.joint = t["joint"].get<std::string>();
  else if (t["joint"].is_number_unsigned())
    c.joint = std::to_string(t["joint"].get<uint64_t>());
  else
    fail(ptr + "/joint", "must be a node name (non-empty string) or a node index (non-negative integer)");
  for (const char* key : {"min", "max"}) {
    if (!t.contains(key)) continue;
    if (!t[key].is_number() || !std::isfinite(t[key].get<double>())) fail(ptr + "/" + key, "must be a finite number");
    (std::string(key) == "min" ? c.min : c.max) = t[key].get<double>();
  }
  if (t.contains("unit")) {
    if (!t["unit"].is_string()) fail(ptr + "/unit", "must be a string such as \"N*m\"");
    c.unit = t["unit"].get<std::string>();
  }
  return c;
}

// "torques": a non-empty array of channels with distinct joints.
void read_channels(const nlohmann::json& t, const Fail& fail, std::vector<ManifestChannel>& out) {
  if (!t.is_array() || t.empty())
    fail("/torques", "must be a non-empty array of {\"joint\": ..., \"min\": ..., \"max\": ..., \"unit\": ...}, one per torque channel");
  if (t.size() > static_cast<size_t>(kMaxTorqueChannels))
    fail("/torques", "has " + std::to_string(t.size()) + " channels; at most " + std::to_string(kMaxTorqueChannels) + " are supported");
  for (size_t k = 0; k < t.size(); ++k) {
    const std::string ptr = "/torques/" + std::to_string(k);
    out.push_back(read_channel(t[k], ptr, fail));
    for (size_t j = 0; j < k; ++j)
      if (out[j].joint == out[k].joint)
        fail(ptr + "/joint", "channel '" + out[k].joint + "' is already /torques/" + std::to_string(j) +
                                 "; each joint carries one channel (merge them into one)");
  }
}

std::string channel_list(const std::vector<ManifestChannel>& channels) {
  std::string s;
  for (const ManifestChannel& c : channels) s += (s.empty() ? "'" : ", '") + c.joint + "'";
  return s;
}

// An example's torque: a number (one channel) or an object naming a value for every channel.
std::vector<double> example_torques(const nlohmann::json& t, const std::string& ptr, const std::vector<ManifestChannel>& channels,
                                    const Fail& fail) {
  std::vector<double> out(channels.size());
  if (t.is_number()) {
    if (channels.size() > 1)
      fail(ptr, "a manifest with several channels needs an object naming a value for every channel (" + channel_list(channels) + ")");
    if (!std::isfinite(t.get<double>())) fail(ptr, "required: a finite number");
    out[0] = t.get<double>();
    return out;
  }
  if (!t.is_object())
    fail(ptr, channels.size() > 1 ? "must be an object naming a value for every channel (" + channel_list(channels) + ")"
                                  : "required: a finite number");
  for (const auto& [key, value] : t.items()) {
    size_t k = 0;
    while (k < channels.size() && channels[k].joint != key) ++k;
    if (k == channels.size()) fail(ptr + "/" + key, "names no channel; the channels are " + channel_list(channels));
    if (!value.is_number() || !std::isfinite(value.get<double>())) fail(ptr + "/" + key, "must be a finite number");
    out[k] = value.get<double>();
  }
  for (const ManifestChannel& c : channels)
    if (!t.contains(c.joint))
      fail(ptr,
           "has no value for channel '" + c.joint + "'; every example names a torque for every channel (" + channel_list(channels) + ")");
  return out;
}

}  // namespace

// Through the loaders' reader: regular files only (a FIFO is refused, never a blocking open).
Manifest read_manifest(const std::string& path) {
  return parse_manifest(read_regular_file(path, path + ": cannot open the manifest"), path);
}

Manifest parse_manifest(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number such as 1e400
    throw Error(path + ": not valid JSON (" + without_json_tags(e.what()) + "); fix the manifest (see README: manifest format)");
  }
  auto fail = [&](const std::string& pointer, const std::string& what) { throw Error(path + ": " + pointer + ": " + what); };
  if (!j.is_object()) fail("/", "the manifest must be a JSON object");
  Manifest m;
  m.path = path;
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& rel) { return (dir / rel).lexically_normal().string(); };
  if (!j.contains("rig") || !j["rig"].is_string() || j["rig"].get<std::string>().empty())
    fail("/rig", "required: the path of the rig glTF, relative to the manifest");
  m.rig = resolve(j["rig"].get<std::string>());
  if (j.contains("mesh")) {
    if (!j["mesh"].is_string()) fail("/mesh", "must be the name of the skinned mesh node (a string)");
    m.mesh = j["mesh"].get<std::string>();
  }
  if (j.contains("torque") && j.contains("torques"))
    fail("/torques", "give either \"torque\" (one channel) or \"torques\" (several channels), not both");
  if (j.contains("torques"))
    read_channels(j["torques"], fail, m.channels);
  else if (!j.contains("torque") || !j["torque"].is_object())
    fail("/torque", "required: {\"joint\": ..., \"min\": ..., \"max\": ..., \"unit\": ...} (or \"torques\": [...] for several channels)");
  else
    m.channels.push_back(read_channel(j["torque"], "/torque", fail));
  // One channel, in either form, is the one-channel manifest.
  m.torque_joint = m.channels[0].joint;
  m.torque_min = m.channels[0].min;
  m.torque_max = m.channels[0].max;
  m.unit = m.channels[0].unit;
  const bool several = m.channels.size() > 1;
  if (!j.contains("examples") || !j["examples"].is_array() || j["examples"].empty())
    fail("/examples", "required: a non-empty array of {\"file\", \"torque\"}");
  for (size_t i = 0; i < j["examples"].size(); ++i) {
    const auto& e = j["examples"][i];
    const std::string ptr = "/examples/" + std::to_string(i);
    if (!e.is_object()) fail(ptr, "must be an object {\"file\": ..., \"torque\": ...}");
    if (!e.contains("file") || !e["file"].is_string()) fail(ptr + "/file", "required: the example glTF's path, relative to the manifest");
    ManifestExample me{resolve(e["file"].get<std::string>()), 0.0, {}};
    if (!e.contains("torque"))
      fail(ptr + "/torque", several ? "required: an object naming a value for every channel" : "required: a finite number");
    me.torques = example_torques(e["torque"], ptr + "/torque", m.channels, fail);
    me.torque = me.torques[0];
    m.examples.push_back(std::move(me));
  }
  if (!several) m.channels.clear();
  for (const ManifestChannel& c : several ? m.channels : std::vector<ManifestChannel>{})
    if (c.min && c.max && !(*c.min < *c.max)) fail("/torques", "channel '" + c.joint + "': min must be smaller than max");
  if (m.torque_min && m.torque_max && !(*m.torque_min < *m.torque_max)) fail("/torque", "min must be smaller than max");
  return m;
}

}  // namespace tsk
