// remember_gltf_inputs (<torqueskin/output_safety.h>): the files a glTF names, for readers outside
// the loaders. Lenient on purpose: it only widens the set of files no output may replace.
#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>

#include "io/gltf_guard.h"

namespace tsk {

namespace {

// The JSON text of a .gltf, or of a .glb's JSON chunk.
std::string gltf_json_text(const std::string& bytes) {
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return bytes;
  uint32_t json_len = 0;
  std::memcpy(&json_len, bytes.data() + 12, 4);
  return bytes.substr(20, std::min<size_t>(json_len, bytes.size() - 20));
}

void remember_uris(const nlohmann::json& doc, const char* key, const std::string& folder, const std::string& path) {
  const auto list = doc.find(key);
  if (list == doc.end() || !list->is_array()) return;
  for (size_t i = 0; i < list->size(); ++i) {
    const nlohmann::json& item = (*list)[i];
    if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
    const std::string uri = item["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    try {
      remember_input_file(resolve_external_uri(uri, folder, path, true));
    } catch (const Error&) {
      remember_input_file((std::filesystem::path(folder) / uri).string());  // lint reads it even so
    }
  }
}

}  // namespace

void remember_gltf_inputs(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_regular_file(path);  // remembers the file itself
  } catch (const Error&) {
    return;
  }
  const std::string text = gltf_json_text(bytes);
  size_t deepest_at = 0;
  if (json_nesting_depth(text.data(), text.size(), deepest_at) > kMaxGltfJsonDepth) return;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return;
  const std::string folder = std::filesystem::path(path).parent_path().string();
  remember_uris(doc, "buffers", folder, path);
  remember_uris(doc, "images", folder, path);
}

}  // namespace tsk
