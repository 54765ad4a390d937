#include "lint/json_checks.h"

#include <cfloat>
#include <cmath>

#include "util/json_message.h"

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

}  // namespace

bool parse_document(std::string_view text, int64_t file_offset, json& out, Collector& report) {
  size_t deepest_at = 0;
  if (json_nesting_depth(text.data(), text.size(), deepest_at) > kMaxJsonDepth) {
    size_t line, column;
    line_column(text, deepest_at, line, column);
    report.add_at_offset("INVALID_JSON", file_offset + static_cast<int64_t>(deepest_at),
                         "Invalid JSON data at line " + std::to_string(line) + ", column " + std::to_string(column) +
                             ": nesting deeper than " + std::to_string(kMaxJsonDepth) +
                             " levels (no glTF needs that many; loaders recurse into it).");
    return false;
  }
  try {
    out = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    const size_t at = e.byte > 0 ? e.byte - 1 : 0;
    size_t line, column;
    line_column(text, at, line, column);
    std::string what = without_json_tags(e.what());
    const size_t colon = what.find(": ", what.find("parse error"));
    if (colon != std::string::npos) what = what.substr(colon + 2);
    report.add_at_offset(
        "INVALID_JSON", file_offset + static_cast<int64_t>(at),
        "Invalid JSON data at line " + std::to_string(line) + ", column " + std::to_string(column) + ". Parser output: " + what);
    return false;
  } catch (const json::exception& e) {
    // Number overflow (1e400) and the like: nlohmann reports no position, so find the token.
    const std::string what = without_json_tags(e.what());
    size_t at = 0;
    const size_t q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0) {
      const size_t found = text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (found != std::string_view::npos) at = found;
    }
    size_t line, column;
    line_column(text, at, line, column);
    report.add_at_offset(
        "INVALID_JSON", file_offset + static_cast<int64_t>(at),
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

}  // namespace tsk::lint
