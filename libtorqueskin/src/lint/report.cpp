#include "lint/report.h"

namespace tsk::lint {

void Collector::push(Message m) {
  const CodeInfo* info = find_code(m.code);
  // An unregistered code is a bug in the lint itself; report it as an error rather than hide it.
  m.severity = info ? info->severity : Severity::Error;
  if (m.severity == Severity::Error) ++errors_;
  size_t& n = per_code_[m.code];
  if (++n > kMaxPerCode) {
    ++dropped_;
    return;
  }
  messages_.push_back(std::move(m));
}

void Collector::add(const std::string& code, const std::string& pointer, const std::string& message) {
  Message m;
  m.code = code;
  m.pointer = pointer;
  m.message = message;
  push(std::move(m));
}

void Collector::add_at_offset(const std::string& code, int64_t offset, const std::string& message) {
  Message m;
  m.code = code;
  m.offset = offset < 0 ? 0 : offset;
  m.message = message;
  push(std::move(m));
}

FileReport make_report(const std::string& uri, const std::string& mime_type, const Collector& collected, const ReportOptions& options,
                       ojson info) {
  FileReport r;
  r.uri = uri;
  r.mime_type = mime_type;
  r.info = std::move(info);
  r.truncated = collected.dropped() > 0;
  for (Message m : collected.messages()) {
    auto o = options.overrides.find(m.code);
    if (o != options.overrides.end()) m.severity = o->second;
    if (options.ignore.count(m.code)) continue;
    if (!options.only.empty() && !options.only.count(m.code)) continue;
    ++r.all_counts[static_cast<int>(m.severity)];
    if (options.max_issues && r.messages.size() >= options.max_issues) {
      r.truncated = true;
      continue;
    }
    ++r.counts[static_cast<int>(m.severity)];
    r.messages.push_back(std::move(m));
  }
  // Messages the collector bounded out still count.
  for (const auto& [code, total] : collected.totals()) {
    if (total <= Collector::kMaxPerCode || options.ignore.count(code) || (!options.only.empty() && !options.only.count(code))) continue;
    auto o = options.overrides.find(code);
    const CodeInfo* info = find_code(code);
    const Severity s = o != options.overrides.end() ? o->second : info ? info->severity : Severity::Error;
    r.all_counts[static_cast<int>(s)] += total - Collector::kMaxPerCode;
  }
  return r;
}

ojson to_khronos_json(const FileReport& r, const std::string& validator_version) {
  ojson messages = ojson::array();
  for (const Message& m : r.messages) {
    ojson j;
    j["code"] = m.code;
    j["message"] = m.message;
    j["severity"] = static_cast<int>(m.severity);
    if (m.offset >= 0)
      j["offset"] = m.offset;
    else
      j["pointer"] = m.pointer;
    messages.push_back(std::move(j));
  }
  ojson out;
  out["uri"] = r.uri;
  out["mimeType"] = r.mime_type;
  out["validatorVersion"] = validator_version;
  out["issues"] = {{"numErrors", r.counts[0]}, {"numWarnings", r.counts[1]}, {"numInfos", r.counts[2]},
                   {"numHints", r.counts[3]},  {"messages", messages},       {"truncated", r.truncated}};
  out["info"] = r.info;
  return out;
}

std::string to_text_lines(const FileReport& r) {
  std::string out;
  for (const Message& m : r.messages) {
    out += r.uri + ": " + severity_name(m.severity) + " " + m.code + " ";
    out += m.offset >= 0 ? "@" + std::to_string(m.offset) : (m.pointer.empty() ? std::string("(root)") : m.pointer);
    out += ": " + m.message + "\n";
  }
  return out;
}

}  // namespace tsk::lint
