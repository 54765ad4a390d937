// Validating a fitted asset (`torqueskin lint`): from its bytes up — the container, the JSON, buffers
// and accessors, the core skinning data, the TSK_torque_skinning extension and its numbers, and
// (when nothing so far is an error) torqueskin's own loaders and a smoke evaluation. Every problem is
// a message with a code (docs/lint-codes.md; lint_codes() is the table); reports follow the Khronos
// glTF-Validator's JSON format.
//
// Input: a .glb/.gltf path or its bytes; LintReportOptions (severity overrides, ignore/only, cap).
// Output: LintResult: the kept messages, counts per severity (index 0 error, 1 warning, 2 info,
// 3 hint), the report as text lines and as the validator's JSON object (serialised).
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tsk {

// The validator's numbering.
enum class LintSeverity : int { Error = 0, Warning = 1, Info = 2, Hint = 3 };
const char* lint_severity_name(LintSeverity s);  // "error", "warning", "info", "hint"
// Accepts the names above (any case) or the digits 0..3.
bool parse_lint_severity(const std::string& text, LintSeverity& out);

struct LintCode {
  std::string code;
  LintSeverity severity = LintSeverity::Error;  // default severity
  std::string meaning;                          // one line: what is wrong
  std::string fix;                              // one line: what to do about it
};
const std::vector<LintCode>& lint_codes();
bool is_lint_code(const std::string& code);

// The version string reports carry ("torqueskin-lint x.y.z").
const char* lint_version();

struct LintReportOptions {
  size_t max_issues = 0;               // per file; 0: no limit
  std::set<std::string> ignore, only;  // codes (check them with is_lint_code)
  std::map<std::string, LintSeverity> overrides;
};

struct LintMessage {
  std::string code, message;
  LintSeverity severity = LintSeverity::Error;
  std::string pointer;  // RFC 6901 JSON Pointer into the glTF JSON (when offset < 0)
  int64_t offset = -1;  // byte offset in the file, for container and JSON-syntax problems
};

struct LintResult {
  std::string uri, mime_type;
  std::vector<LintMessage> messages;    // after the options, at most max_issues
  bool truncated = false;               // messages were dropped (max_issues or the per-code bound)
  size_t counts[4] = {0, 0, 0, 0};      // of the kept messages, per severity
  size_t all_counts[4] = {0, 0, 0, 0};  // every message after the options (what an exit status is decided on)
  std::string text;                     // "FILE: error CODE /pointer: message" per message, each ending in "\n"
  std::string json;                     // the validator's report object, compact
  std::string summary_json;             // its `info` (with "TSK_torque_skinning", the model's summary), compact
};

// Throws tsk::Error only when the file cannot be read at all.
LintResult lint_file(const std::string& path, const LintReportOptions& options = {});
// `name`: the file type (.glb) and messages; `base_dir` resolves a .gltf's relative buffer URIs.
LintResult lint_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir,
                      const LintReportOptions& options = {});

// One line about a file: its verdict (`failed` decides FAILED / passed), its counts, and what the
// model holds when there is one (without a newline).
std::string lint_summary_line(const LintResult& result, bool failed);

// The validator's JSON for the files: the one report object, or an array of them; pretty-printed
// (2 spaces), without a trailing newline.
std::string lint_report_json(const std::vector<LintResult>& results);

// Writes `text` to `path` atomically (a temporary beside it, then renamed). Throws tsk::Error.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace tsk
