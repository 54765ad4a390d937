#include "dynamics/torque_track_writer.h"

#include <torqueskin/types.h>

#include <cmath>

namespace tsk::dynamics {

namespace {
constexpr const char* kPointerExtension = "KHR_animation_pointer";

// The channel's pointer when it is a KHR_animation_pointer channel, else "".
std::string channel_pointer(const ojson& channel) {
  if (!channel.is_object() || !channel.contains("target") || !channel["target"].is_object()) return {};
  const ojson& target = channel["target"];
  if (target.value("path", std::string()) != "pointer" || !target.contains("extensions")) return {};
  const ojson& ext = target["extensions"];
  if (!ext.is_object() || !ext.contains(kPointerExtension) || !ext[kPointerExtension].is_object()) return {};
  const ojson& p = ext[kPointerExtension];
  return p.contains("pointer") && p["pointer"].is_string() ? p["pointer"].get<std::string>() : std::string();
}

void list_extension_used(ojson& json) {
  ojson& used = json["extensionsUsed"];
  if (!used.is_array()) used = ojson::array();
  for (const auto& name : used)
    if (name.is_string() && name.get<std::string>() == kPointerExtension) return;
  used.push_back(kPointerExtension);
}
}  // namespace

std::string torque_value_pointer(int node, int channel) {
  const std::string base = "/nodes/" + std::to_string(node) + "/extensions/TSK_torque_skinning/";
  return channel < 0 ? base + "torque/value" : base + "torques/" + std::to_string(channel) + "/value";
}

bool write_torque_track(AssetDocument& doc, const std::string& file, size_t clip, const std::string& pointer,
                        const std::vector<double>& times, const std::vector<double>& values) {
  const std::string where = file + ": /animations/" + std::to_string(clip);
  if (!doc.json.contains("animations") || !doc.json["animations"].is_array() || clip >= doc.json["animations"].size() ||
      !doc.json["animations"][clip].is_object())
    throw Error(where + ": no such animation object; pick a clip the asset has");
  ojson& anim = doc.json["animations"][clip];
  if (!anim.contains("channels") || !anim["channels"].is_array() || !anim.contains("samplers") || !anim["samplers"].is_array())
    throw Error(where + ": the animation needs `channels` and `samplers` arrays (glTF 2.0 §5.3); fix the clip");
  if (times.size() != values.size() || times.size() < 2) throw Error(where + ": a torque track needs two keys or more (internal)");
  std::vector<float> t(times.size()), v(values.size());
  for (size_t k = 0; k < times.size(); ++k) {
    t[k] = static_cast<float>(times[k]);
    v[k] = static_cast<float>(values[k]);
    if (!std::isfinite(t[k]) || !std::isfinite(v[k]) || (k > 0 && !(t[k] > t[k - 1])))
      throw Error(where + ": key " + std::to_string(k) + " of the torque track is not finite or its time does not increase (internal)");
  }
  GltfBuilder builder(doc.json, doc.bin);
  const int input = builder.add_floats(t, "SCALAR", 0, true);
  const int output = builder.add_floats(v, "SCALAR");
  builder.finish();
  const ojson sampler = {{"input", input}, {"interpolation", "LINEAR"}, {"output", output}};

  ojson& channels = anim["channels"];
  ojson& samplers = anim["samplers"];
  for (auto& channel : channels) {
    if (channel_pointer(channel) != pointer) continue;
    // Rewrite its sampler in place when no other channel shares it; else give this channel its own.
    const ojson& s = channel["sampler"];
    size_t users = 0;
    for (const auto& c : channels) users += c.contains("sampler") && c["sampler"] == s ? 1 : 0;
    if (s.is_number_unsigned() && s.get<size_t>() < samplers.size() && users == 1) {
      samplers[s.get<size_t>()] = sampler;
    } else {
      samplers.push_back(sampler);
      channel["sampler"] = samplers.size() - 1;
    }
    list_extension_used(doc.json);
    return true;
  }
  samplers.push_back(sampler);
  channels.push_back(
      {{"sampler", samplers.size() - 1}, {"target", {{"path", "pointer"}, {"extensions", {{kPointerExtension, {{"pointer", pointer}}}}}}}});
  list_extension_used(doc.json);
  return false;
}

}  // namespace tsk::dynamics
