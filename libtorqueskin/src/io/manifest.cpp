#include "io/manifest.h"

#include <torqueskin/types.h>

#include "io/gltf_guard.h"
#include "util/json_message.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace tsk {

namespace fs = std::filesystem;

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
  if (!j.contains("torque") || !j["torque"].is_object())
    fail("/torque", "required: {\"joint\": ..., \"min\": ..., \"max\": ..., \"unit\": ...}");
  const auto& t = j["torque"];
  if (!t.contains("joint")) fail("/torque/joint", "required: the torque joint's node name (or node index)");
  if (t["joint"].is_string())
    m.torque_joint = t["joint"].get<std::string>();
  else if (t["joint"].is_number_unsigned())
    m.torque_joint = std::to_string(t["joint"].get<uint64_t>());
  else
    fail("/torque/joint", "must be a node name (string) or a node index (non-negative integer)");
  for (const char* key : {"min", "max"}) {
    if (!t.contains(key)) continue;
    if (!t[key].is_number() || !std::isfinite(t[key].get<double>())) fail(std::string("/torque/") + key, "must be a finite number");
    (std::string(key) == "min" ? m.torque_min : m.torque_max) = t[key].get<double>();
  }
  if (t.contains("unit")) {
    if (!t["unit"].is_string()) fail("/torque/unit", "must be a string such as \"N*m\"");
    m.unit = t["unit"].get<std::string>();
  }
  if (!j.contains("examples") || !j["examples"].is_array() || j["examples"].empty())
    fail("/examples", "required: a non-empty array of {\"file\", \"torque\"}");
  for (size_t i = 0; i < j["examples"].size(); ++i) {
    const auto& e = j["examples"][i];
    const std::string ptr = "/examples/" + std::to_string(i);
    if (!e.is_object()) fail(ptr, "must be an object {\"file\": ..., \"torque\": ...}");
    if (!e.contains("file") || !e["file"].is_string()) fail(ptr + "/file", "required: the example glTF's path, relative to the manifest");
    if (!e.contains("torque") || !e["torque"].is_number() || !std::isfinite(e["torque"].get<double>()))
      fail(ptr + "/torque", "required: a finite number");
    m.examples.push_back({resolve(e["file"].get<std::string>()), e["torque"].get<double>()});
  }
  if (m.torque_min && m.torque_max && !(*m.torque_min < *m.torque_max)) fail("/torque", "min must be smaller than max");
  return m;
}

}  // namespace tsk
