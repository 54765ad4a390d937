// <torqueskin/lint.h> over the lint's own entry points (lint/lint.h, lint/report.h, lint/codes.h).
#include <torqueskin/lint.h>
#include <torqueskin/types.h>

#include <cstdio>

#include "lint/lint.h"
#include "util/gltf_builder.h"

namespace tsk {

namespace {

using lint::ojson;

std::string dump(const ojson& j, int indent) { return j.dump(indent, ' ', false, ojson::error_handler_t::replace); }

std::vector<LintCode> make_codes() {
  std::vector<LintCode> out;
  for (const lint::CodeInfo& c : lint::code_table()) out.push_back({c.code, static_cast<LintSeverity>(c.severity), c.meaning, c.fix});
  return out;
}

LintResult to_result(const std::string& uri, const lint::LintOutcome& outcome, const LintReportOptions& options) {
  lint::ReportOptions o;
  o.max_issues = options.max_issues;
  o.ignore = options.ignore;
  o.only = options.only;
  for (const auto& [code, sev] : options.overrides) o.overrides[code] = static_cast<lint::Severity>(sev);
  const lint::FileReport r = lint::make_report(uri, outcome.mime_type, outcome.messages, o, outcome.info);
  LintResult out;
  out.uri = r.uri;
  out.mime_type = r.mime_type;
  for (const lint::Message& m : r.messages)
    out.messages.push_back({m.code, m.message, static_cast<LintSeverity>(m.severity), m.pointer, m.offset});
  out.truncated = r.truncated;
  for (int k = 0; k < 4; ++k) out.counts[k] = r.counts[k], out.all_counts[k] = r.all_counts[k];
  out.text = lint::to_text_lines(r);
  out.json = dump(lint::to_khronos_json(r, lint::kLintVersion), -1);
  out.summary_json = dump(r.info, -1);
  return out;
}

std::string plural(size_t n, const char* word, const char* words = nullptr) {
  return std::to_string(n) + " " + (n == 1 ? std::string(word) : words ? std::string(words) : std::string(word) + "s");
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const char* lint_severity_name(LintSeverity s) { return lint::severity_name(static_cast<lint::Severity>(s)); }

bool parse_lint_severity(const std::string& text, LintSeverity& out) {
  lint::Severity s;
  if (!lint::parse_severity(text, s)) return false;
  out = static_cast<LintSeverity>(s);
  return true;
}

const std::vector<LintCode>& lint_codes() {
  static const std::vector<LintCode> codes = make_codes();
  return codes;
}

bool is_lint_code(const std::string& code) { return lint::find_code(code) != nullptr; }

const char* lint_version() { return lint::kLintVersion.c_str(); }

LintResult lint_file(const std::string& path, const LintReportOptions& options) {
  return to_result(path, lint::lint_file(path, lint::LintOptions{}), options);
}

LintResult lint_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir, const LintReportOptions& options) {
  return to_result(name, lint::lint_bytes(bytes, name, base_dir, lint::LintOptions{}), options);
}

std::string lint_summary_line(const LintResult& r, bool failed) {
  const ojson info = ojson::parse(r.summary_json);
  std::string s = r.uri + ": " +
                  (failed            ? "FAILED"
                   : r.all_counts[1] ? "passed with warnings"
                                     : "passed") +
                  ": " + plural(r.all_counts[0], "error") + ", " + plural(r.all_counts[1], "warning") + ", " +
                  plural(r.all_counts[2], "info");
  if (r.truncated) s += " (report truncated)";
  auto it = info.find("TSK_torque_skinning");
  if (!failed && it != info.end() && it->is_object()) {
    const ojson& t = *it;
    // One channel: "torque on node N 'name' in [min, max] unit"; several: each channel the same way.
    auto channel = [&](const ojson& tq) {
      const std::string name = tq["jointName"].get<std::string>();
      return "node " + std::to_string(tq["joint"].get<int>()) + (name.empty() ? "" : " '" + name + "'") + " in [" +
             number(tq["min"].get<double>()) + ", " + number(tq["max"].get<double>()) + "] " + tq["unit"].get<std::string>();
    };
    std::string torque;
    if (t.contains("torques")) {
      torque = std::to_string(t["torques"].size()) + " torque channels (";
      for (size_t k = 0; k < t["torques"].size(); ++k) torque += (k ? "; " : "") + channel(t["torques"][k]);
      torque += ")";
    } else {
      torque = "torque on " + channel(t["torque"]);
    }
    s += "; " + t["formulation"].get<std::string>() + ", " + plural(t["triangles"].get<size_t>(), "triangle") + " (" +
         std::to_string(t["activeTriangles"].get<size_t>()) + " active), " +
         plural(t["weldedVertices"].get<size_t>(), "welded vertex", "welded vertices") + ", " +
         plural(t["skinJoints"].get<size_t>(), "joint") + ", " + torque + ", factor " + std::to_string(t["factor"]["size"].get<size_t>()) +
         " (" + std::to_string(t["factor"]["nonZeros"].get<size_t>()) + " non-zeros)";
    if (t.contains("restShape"))
      s += ", rest shape reproduced to " + number(t["restShape"]["deviation"].get<double>()) + " of the bbox diagonal";
  }
  auto bytes = info.find("fileBytes");
  if (bytes != info.end()) s += ", " + std::to_string(bytes->get<size_t>()) + " bytes";
  auto buffers = info.find("bufferBytes");  // a .gltf's buffers live in other files or data URIs
  if (r.mime_type != "model/gltf-binary" && buffers != info.end() && buffers->get<size_t>() > 0)
    s += " (+ " + std::to_string(buffers->get<size_t>()) + " bytes of buffers)";
  return s;
}

std::string lint_report_json(const std::vector<LintResult>& results) {
  ojson reports = ojson::array();
  for (const LintResult& r : results) reports.push_back(ojson::parse(r.json));
  return dump(reports.size() == 1 ? reports[0] : reports, 2);
}

void write_text_file(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

}  // namespace tsk
