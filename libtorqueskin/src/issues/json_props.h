// Typed reading of glTF JSON for the extension reader and lint: each getter reports a missing or
// mistyped property into an IssueSink with the Khronos validator's codes and an RFC 6901 pointer.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "issues/issue_sink.h"

namespace tsk::lint {

using json = nlohmann::json;

// The JSON type of a value, as messages name it ("object", "integer", ...).
const char* type_name(const json& v);

// RFC 6901 pointers: `base` + "/" + the escaped token.
std::string pointer_join(const std::string& base, const std::string& token);
std::string pointer_join(const std::string& base, size_t index);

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
