// `torqueskin lint FILE... [--format text|json] [-o REPORT.json] [--max-issues N] [--ignore CODES]
// [--only CODES] [--override CODE=SEVERITY,...] [--fail-on error|warning]`: the checks are in
// libtorqueskin/src/lint; this file parses the options, prints, and picks the exit status
// (0 clean, 1 problems at the --fail-on level, 2 could not run).
#include <torqueskin/types.h>

#include <chrono>
#include <cstdio>

#include "commands.h"
#include "lint/lint.h"
#include "log.h"
#include "util/gltf_builder.h"

namespace tsk::cli {

namespace {

using lint::ojson;

std::string dump(const ojson& j) { return j.dump(2, ' ', false, ojson::error_handler_t::replace); }

void print_codes() {
  std::printf("| Code | Severity | Meaning | Fix |\n|---|---|---|---|\n");
  for (const lint::CodeInfo& c : lint::code_table()) std::printf("| `%s` | %s | %s | %s |\n", c.code, lint::severity_name(c.severity), c.meaning, c.fix);
}

// Validates CODE lists against the table (a typo would silently filter nothing).
bool parse_codes(const std::vector<std::string>& in, std::set<std::string>& out, const char* option) {
  for (const std::string& code : in) {
    if (code.empty()) continue;
    if (!lint::find_code(code)) {
      report_error(std::string("lint: ") + option + ": unknown code '" + code + "' (torqueskin lint --list-codes lists them)", 2);
      return false;
    }
    out.insert(code);
  }
  return true;
}

std::string plural(size_t n, const char* word, const char* words = nullptr) {
  return std::to_string(n) + " " + (n == 1 ? std::string(word) : words ? std::string(words) : std::string(word) + "s");
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The one-line summary of a file: its verdict, and what the model holds when there is one.
std::string summary_line(const lint::FileReport& r, bool failed) {
  std::string s = r.uri + ": " + (failed ? "FAILED" : r.all_counts[1] ? "passed with warnings" : "passed") + ": " + plural(r.all_counts[0], "error") + ", " +
                  plural(r.all_counts[1], "warning") + ", " + plural(r.all_counts[2], "info");
  if (r.truncated) s += " (report truncated)";
  auto it = r.info.find("TSK_torque_skinning");
  if (!failed && it != r.info.end() && it->is_object()) {
    const ojson& t = *it;
    const ojson& tq = t["torque"];
    const std::string name = tq["jointName"].get<std::string>();
    s += "; " + t["formulation"].get<std::string>() + ", " + plural(t["triangles"].get<size_t>(), "triangle") + " (" + std::to_string(t["activeTriangles"].get<size_t>()) +
         " active), " + plural(t["weldedVertices"].get<size_t>(), "welded vertex", "welded vertices") + ", " + plural(t["skinJoints"].get<size_t>(), "joint") + ", torque on node " +
         std::to_string(tq["joint"].get<int>()) + (name.empty() ? "" : " '" + name + "'") + " in [" + number(tq["min"].get<double>()) + ", " + number(tq["max"].get<double>()) + "] " +
         tq["unit"].get<std::string>() + ", factor " + std::to_string(t["factor"]["size"].get<size_t>()) + " (" + std::to_string(t["factor"]["nonZeros"].get<size_t>()) + " non-zeros)";
    if (t.contains("restShape")) s += ", rest shape reproduced to " + number(t["restShape"]["deviation"].get<double>()) + " of the bbox diagonal";
  }
  auto bytes = r.info.find("fileBytes");
  if (bytes != r.info.end()) s += ", " + std::to_string(bytes->get<size_t>()) + " bytes";
  auto buffers = r.info.find("bufferBytes");  // a .gltf's buffers live in other files or data URIs
  if (r.mime_type != "model/gltf-binary" && buffers != r.info.end() && buffers->get<size_t>() > 0)
    s += " (+ " + std::to_string(buffers->get<size_t>()) + " bytes of buffers)";
  return s;
}

}  // namespace

int run_lint(const GlobalArgs& global, const LintArgs& args) {
  if (args.list_codes) {
    print_codes();
    return 0;
  }
  if (args.files.empty()) return report_error("lint: no file given (torqueskin lint FILE.glb ...)", 2);
  lint::ReportOptions options;
  options.max_issues = static_cast<size_t>(args.max_issues);
  if (!parse_codes(args.ignore, options.ignore, "--ignore") || !parse_codes(args.only, options.only, "--only")) return 2;
  for (const std::string& o : args.overrides) {
    if (o.empty()) continue;
    const size_t eq = o.find('=');
    lint::Severity sev;
    if (eq == std::string::npos || !lint::parse_severity(o.substr(eq + 1), sev))
      return report_error("lint: --override " + o + ": expected CODE=error|warning|info|hint", 2);
    if (!lint::find_code(o.substr(0, eq))) return report_error("lint: --override: unknown code '" + o.substr(0, eq) + "' (torqueskin lint --list-codes lists them)", 2);
    options.overrides[o.substr(0, eq)] = sev;
  }
  const bool fail_on_warning = args.fail_on == "warning";
  bool unreadable = false, failed = false;
  ojson reports = ojson::array();
  for (const std::string& file : args.files) {
    const auto t0 = std::chrono::steady_clock::now();
    lint::LintOutcome outcome;
    try {
      outcome = lint::lint_file(file, lint::LintOptions{});
    } catch (const std::exception& e) {
      report_error(std::string("lint: ") + e.what(), 2);
      unreadable = true;
      continue;
    }
    const lint::FileReport r = lint::make_report(file, outcome.mime_type, outcome.messages, options, outcome.info);
    const bool file_failed = r.all_counts[0] > 0 || (fail_on_warning && r.all_counts[1] > 0);
    failed = failed || file_failed;
    if (args.format == "text") {
      std::fputs(lint::to_text_lines(r).c_str(), stdout);
      std::printf("%s\n", summary_line(r, file_failed).c_str());
    }
    reports.push_back(lint::to_khronos_json(r, lint::kLintVersion));
    if (global.verbose)
      std::fprintf(stderr, "lint: %s: %.3f s\n", file.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const ojson out = reports.size() == 1 ? reports[0] : reports;
  if (args.format == "json") std::printf("%s\n", dump(out).c_str());
  if (!args.output.empty()) {
    try {
      write_file_atomic(args.output, dump(out) + "\n");
      log_line(global, "wrote " + args.output);
    } catch (const Error& e) {
      return report_error(e.what(), 2);
    }
  }
  return unreadable ? 2 : failed ? 1 : 0;
}

}  // namespace tsk::cli
