#include "issues/json_props.h"

#include <cmath>

namespace tsk::lint {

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

std::string pointer_join(const std::string& base, const std::string& token) {
  std::string out = base + "/";
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string pointer_join(const std::string& base, size_t index) { return base + "/" + std::to_string(index); }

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
    if (std::isfinite(d) && std::floor(d) == d)
      report_.add("INTEGER_WRITTEN_AS_FLOAT", ptr, "Integer value is written with fractional part: " + v.dump() + ".");
    else
      mismatch(v, ptr, "integer");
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
bool Props::integer(const json& obj, const std::string& ptr, const char* key, bool required, int64_t& value, int64_t min,
                    int64_t max) const {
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
