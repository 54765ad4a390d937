// nlohmann::json's exception texts for users: every place that reports a JSON error passes e.what()
// through here, so that no message carries the library's "[json.exception.parse_error.101] " tags.
#pragma once
#include <string>

namespace tsk {

// `text` without its "[json.exception.KIND.N] " tags; the sentence after each is kept.
inline std::string without_json_tags(std::string text) {
  for (size_t at; (at = text.find("[json.exception.")) != std::string::npos;) {
    const size_t end = text.find("] ", at);
    text.erase(at, end == std::string::npos ? std::string::npos : end + 2 - at);
  }
  return text;
}

}  // namespace tsk
