#include "lint/json_checks.h"

#include <cfloat>
#include <cmath>

namespace tsk::lint {

namespace {

void line_column(std::string_view text, size_t offset, size_t& line, size_t& column) {
  line = 1;
  column = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

// Maximum nesting of arrays/objects outside strings, and where it is first exceeded.
int nesting_depth(std::string_view text, size_t& deepest_at) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  deepest_at = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        max_depth = depth;
        if (depth == kMaxJsonDepth + 1) deepest_at = i;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return max_depth;
}

void walk_numbers(const json& v, const std::string& ptr, Collector& report) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) walk_numbers(it.value(), pointer_join(ptr, it.key()), report);
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) walk_numbers(v[i], pointer_join(ptr, i), report);
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::fabs(d) > static_cast<double>(FLT_MAX))
      report.add("TSK_NUMBER_NOT_FLOAT32", ptr, "Number " + v.dump() + " is outside the float32 range (|x| <= 3.4028235e38).");
  }
}

const char* type_name(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "object";
    case json::value_t::array: return "array";
    case json::value_t::string: return "string";
    case json::value_t::boolean: return "boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "integer";
    case json::value_t::number_float: return "number";
    default: return "value";
  }
}

}  // namespace

std::string brief(const json& v) {
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object";
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    if (s.size() <= 40) return v.dump();
    size_t cut = 37;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // keep UTF-8 whole
    return "\"" + s.substr(0, cut) + "...\"";
  }
  return v.dump();
}

bool parse_document(std::string_view text, int64_t file_offset, json& out, Collector& report) {
  size_t deepest_at = 0;
  if (nesting_depth(text, deepest_at) > kMaxJsonDepth) {
    size_t line, column;
    line_column(text, deepest_at, line, column);
    report.add_at_offset("INVALID_JSON", file_offset + static_cast<int64_t>(deepest_at),
                         "Invalid JSON data at line " + std::to_string(line) + ", column " + std::to_string(column) + ": nesting deeper than " +
                             std::to_string(kMaxJsonDepth) + " levels (no glTF needs that many; loaders recurse into it).");
    return false;
  }
  try {
    out = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    const size_t at = e.byte > 0 ? e.byte - 1 : 0;
    size_t line, column;
    line_column(text, at, line, column);
    std::string what = e.what();
    const size_t colon = what.find(": ", what.find("parse error"));
    if (colon != std::string::npos) what = what.substr(colon + 2);
    report.add_at_offset("INVALID_JSON", file_offset + static_cast<int64_t>(at),
                         "Invalid JSON data at line " + std::to_string(line) + ", column " + std::to_string(column) + ". Parser output: " + what);
    return false;
  } catch (const json::exception& e) {
    // Number overflow (1e400) and the like: nlohmann reports no position, so find the token.
    std::string what = e.what();
    size_t at = 0;
    const size_t q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const size_t found = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (found != std::string_view::npos) at = found;
    }
    size_t line, column;
    line_column(text, at, line, column);
    report.add_at_offset("INVALID_JSON", file_offset + static_cast<int64_t>(at),
                         "Invalid JSON data at line " + std::to_string(line) + ", column " + std::to_string(column) + ". Parser output: " + what);
    return false;
  }
  if (!out.is_object()) {
    report.add("TYPE_MISMATCH", "", std::string("Type mismatch. The JSON root is a ") + type_name(out) + ", not an object.");
    return false;
  }
  return true;
}

void check_float32_numbers(const json& doc, Collector& report) { walk_numbers(doc, "", report); }

void Props::mismatch(const json& v, const std::string& ptr, const char* what) const {
  report_.add("TYPE_MISMATCH", ptr, "Type mismatch. Property value " + brief(v) + " (" + type_name(v) + ") is not a '" + what + "'.");
}

const json* Props::get(const json& obj, const std::string& ptr, const char* key, bool required) const {
  if (obj.is_object()) {
    auto it = obj.find(key);
    if (it != obj.end()) return &*it;
  }
  if (required) report_.add("UNDEFINED_PROPERTY", ptr, std::string("Property '") + key + "' must be defined.");
  return nullptr;
}

const json* Props::object(const json& obj, const std::string& ptr, const char* key, bool required) const {
  const json* v = get(obj, ptr, key, required);
  if (v && !v->is_object()) {
    mismatch(*v, pointer_join(ptr, key), "object");
    return nullptr;
  }
  return v;
}

const json* Props::array(const json& obj, const std::string& ptr, const char* key, bool required) const {
  const json* v = get(obj, ptr, key, required);
  if (v && !v->is_array()) {
    mismatch(*v, pointer_join(ptr, key), "array");
    return nullptr;
  }
  return v;
}

bool Props::as_integer(const json& v, const std::string& ptr, int64_t& value) const {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      report_.add("VALUE_NOT_IN_RANGE", ptr, "Value " + v.dump() + " is out of range.");
      return false;
    }
    value = static_cast<int64_t>(u);
    return true;
  }
  if (v.is_number_integer()) {
    value = v.get<int64_t>();
    return true;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && std::floor(d) == d) report_.add("INTEGER_WRITTEN_AS_FLOAT", ptr, "Integer value is written with fractional part: " + v.dump() + ".");
    else mismatch(v, ptr, "integer");
    return false;
  }
  mismatch(v, ptr, "integer");
  return false;
}

bool Props::as_number(const json& v, const std::string& ptr, double& value) const {
  if (!v.is_number()) {
    mismatch(v, ptr, "number");
    return false;
  }
  value = v.get<double>();
  return std::isfinite(value);
}

// The getters below leave `value` untouched unless they succeed: a caller never sees an unchecked index.
bool Props::integer(const json& obj, const std::string& ptr, const char* key, bool required, int64_t& value, int64_t min, int64_t max) const {
  const json* v = get(obj, ptr, key, required);
  if (!v) return false;
  const std::string p = pointer_join(ptr, key);
  int64_t x;
  if (!as_integer(*v, p, x)) return false;
  if (x < min || x > max) {
    report_.add("VALUE_NOT_IN_RANGE", p, "Value " + std::to_string(x) + " is out of range.");
    return false;
  }
  value = x;
  return true;
}

bool Props::index(const json& obj, const std::string& ptr, const char* key, bool required, size_t count, int64_t& value) const {
  const json* v = get(obj, ptr, key, required);
  if (!v) return false;
  const std::string p = pointer_join(ptr, key);
  int64_t x;
  if (!as_integer(*v, p, x)) return false;
  if (x < 0 || static_cast<uint64_t>(x) >= count) {
    report_.add("UNRESOLVED_REFERENCE", p, "Unresolved reference: " + std::to_string(x) + " (there are " + std::to_string(count) + ").");
    return false;
  }
  value = x;
  return true;
}

bool Props::number(const json& obj, const std::string& ptr, const char* key, bool required, double& value) const {
  const json* v = get(obj, ptr, key, required);
  return v && as_number(*v, pointer_join(ptr, key), value);
}

bool Props::string(const json& obj, const std::string& ptr, const char* key, bool required, std::string& value) const {
  const json* v = get(obj, ptr, key, required);
  if (!v) return false;
  if (!v->is_string()) {
    mismatch(*v, pointer_join(ptr, key), "string");
    return false;
  }
  value = v->get<std::string>();
  return true;
}

bool Props::boolean(const json& obj, const std::string& ptr, const char* key, bool required, bool& value) const {
  const json* v = get(obj, ptr, key, required);
  if (!v) return false;
  if (!v->is_boolean()) {
    mismatch(*v, pointer_join(ptr, key), "boolean");
    return false;
  }
  value = v->get<bool>();
  return true;
}

}  // namespace tsk::lint
