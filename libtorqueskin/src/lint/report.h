// The message model of `torqueskin lint` and its two renderings: the Khronos glTF-Validator's JSON
// report ({uri, mimeType, validatorVersion, issues {numErrors, numWarnings, numInfos, numHints,
// messages, truncated}, info}) and one human-readable line per message.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "issues/codes.h"
#include "issues/issue_sink.h"
#include "issues/json_props.h"

namespace tsk::lint {

using ojson = nlohmann::ordered_json;

struct Message {
  std::string code;
  std::string message;
  Severity severity = Severity::Error;
  std::string pointer;  // RFC 6901 JSON Pointer into the glTF JSON (when offset < 0)
  int64_t offset = -1;  // byte offset in the file, for container and JSON-syntax problems
};

// Collects the checks' findings with each code's default severity. Bounded: past kMaxPerCode
// messages of one code the rest are only counted, so a file with a million bad weights stays cheap.
// It is the extension reader's collecting sink (extension/issue_sink.h).
class Collector : public IssueSink {
 public:
  static constexpr size_t kMaxPerCode = 100;
  void add(const std::string& code, const std::string& pointer, const std::string& message) override;
  void add_at_offset(const std::string& code, int64_t offset, const std::string& message);
  const std::vector<Message>& messages() const { return messages_; }
  size_t dropped() const { return dropped_; }
  // Number of messages of default severity Error seen so far (kept or dropped).
  size_t errors() const { return errors_; }
  bool has(const std::string& code) const { return per_code_.count(code) != 0; }
  // Messages seen per code, kept or dropped.
  const std::map<std::string, size_t>& totals() const { return per_code_; }

 private:
  void push(Message m);
  std::vector<Message> messages_;
  std::map<std::string, size_t> per_code_;
  size_t dropped_ = 0, errors_ = 0;
};

// The validator's options. Codes are checked against the table by the CLI.
struct ReportOptions {
  size_t max_issues = 0;  // 0: no limit
  std::set<std::string> ignore, only;
  std::map<std::string, Severity> overrides;
};

struct FileReport {
  std::string uri, mime_type;
  std::vector<Message> messages;        // after the options, at most max_issues
  bool truncated = false;               // messages were dropped (max_issues or the per-code bound)
  size_t counts[4] = {0, 0, 0, 0};      // of the kept messages, per severity (the validator's numErrors...)
  size_t all_counts[4] = {0, 0, 0, 0};  // every message after the options, the bounded-out ones too: what the exit status is decided on
  ojson info = ojson::object();
};

// Applies the options (override, then ignore/only, then max_issues) to the collected messages.
FileReport make_report(const std::string& uri, const std::string& mime_type, const Collector& collected, const ReportOptions& options,
                       ojson info);

// The validator's JSON report object.
ojson to_khronos_json(const FileReport& report, const std::string& validator_version);

// "FILE: error CODE /pointer: message" per message (byte offsets as "@123").
std::string to_text_lines(const FileReport& report);

}  // namespace tsk::lint
