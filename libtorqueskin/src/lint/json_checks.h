// The glTF JSON as text: parsed with nlohmann (syntax errors with line and column), its nesting
// bounded, every number checked to be a finite float32, and typed property access that reports a
// missing or mistyped property with the validator's codes and an RFC 6901 pointer.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "lint/report.h"

namespace tsk::lint {

using json = nlohmann::json;

// Deeper JSON than this is refused: loaders walk extensions and extras recursively.
inline constexpr int kMaxJsonDepth = 64;

// Parses `text` (found at `file_offset` in the file). Reports INVALID_JSON at the byte offset, with
// line and column, or TYPE_MISMATCH when the root is not an object; returns false then.
bool parse_document(std::string_view text, int64_t file_offset, json& out, Collector& report);

// TSK_NUMBER_NOT_FLOAT32 for every number outside the float32 range (glTF stores float32).
void check_float32_numbers(const json& doc, Collector& report);

// Typed access to properties. Each getter returns false (having reported why, when something was
// wrong) unless the value is present and valid; an absent optional property is not reported.
class Props {
 public:
  explicit Props(IssueSink& report) : report_(report) {}

  // The member, or nullptr (UNDEFINED_PROPERTY when required). `obj` must be an object.
  const json* get(const json& obj, const std::string& ptr, const char* key, bool required) const;
  const json* object(const json& obj, const std::string& ptr, const char* key, bool required) const;
  const json* array(const json& obj, const std::string& ptr, const char* key, bool required) const;
  bool integer(const json& obj, const std::string& ptr, const char* key, bool required, int64_t& value, int64_t min = 0,
               int64_t max = std::numeric_limits<int64_t>::max()) const;
  // An index into an array of `count` objects (UNRESOLVED_REFERENCE when out of range).
  bool index(const json& obj, const std::string& ptr, const char* key, bool required, size_t count, int64_t& value) const;
  bool number(const json& obj, const std::string& ptr, const char* key, bool required, double& value) const;
  bool string(const json& obj, const std::string& ptr, const char* key, bool required, std::string& value) const;
  bool boolean(const json& obj, const std::string& ptr, const char* key, bool required, bool& value) const;

  // A value (e.g. an array element) at `ptr`.
  bool as_integer(const json& v, const std::string& ptr, int64_t& value) const;
  bool as_number(const json& v, const std::string& ptr, double& value) const;
  // `what` names the expected type in TYPE_MISMATCH ("object", "array", ...).
  void mismatch(const json& v, const std::string& ptr, const char* what) const;

  IssueSink& report() const { return report_; }

 private:
  IssueSink& report_;
};

// A short rendering of a value for messages (strings quoted, long values cut).
std::string brief(const json& v);

}  // namespace tsk::lint
