// `torqueskin lint FILE... [--format text|json] [-o REPORT.json] [--max-issues N] [--ignore CODES]
// [--only CODES] [--override CODE=SEVERITY,...] [--fail-on error|warning]`: the checks are in
// libtorqueskin/src/lint; this file parses the options, prints, and picks the exit status
// (0 clean, 1 problems at the --fail-on level, 2 could not run).
#include <torqueskin/lint.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <chrono>
#include <cstdio>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

namespace {

void print_codes() {
  std::printf("| Code | Severity | Meaning | Fix |\n|---|---|---|---|\n");
  for (const LintCode& c : lint_codes())
    std::printf("| `%s` | %s | %s | %s |\n", c.code.c_str(), lint_severity_name(c.severity), c.meaning.c_str(), c.fix.c_str());
}

// Validates CODE lists against the table (a typo would silently filter nothing).
bool parse_codes(const std::vector<std::string>& in, std::set<std::string>& out, const char* option) {
  for (const std::string& code : in) {
    if (code.empty()) continue;
    if (!is_lint_code(code)) {
      report_error(std::string("lint: ") + option + ": unknown code '" + code + "' (torqueskin lint --list-codes lists them)", 2);
      return false;
    }
    out.insert(code);
  }
  return true;
}

}  // namespace

int run_lint(const GlobalArgs& global, const LintArgs& args) {
  if (args.list_codes) {
    print_codes();
    return 0;
  }
  if (args.files.empty()) return report_error("lint: no file given (torqueskin lint FILE.glb ...)", 2);
  LintReportOptions options;
  options.max_issues = static_cast<size_t>(args.max_issues);
  if (!parse_codes(args.ignore, options.ignore, "--ignore") || !parse_codes(args.only, options.only, "--only")) return 2;
  for (const std::string& o : args.overrides) {
    if (o.empty()) continue;
    const size_t eq = o.find('=');
    LintSeverity sev;
    if (eq == std::string::npos || !parse_lint_severity(o.substr(eq + 1), sev))
      return report_error("lint: --override " + o + ": expected CODE=error|warning|info|hint", 2);
    if (!is_lint_code(o.substr(0, eq)))
      return report_error("lint: --override: unknown code '" + o.substr(0, eq) + "' (torqueskin lint --list-codes lists them)", 2);
    options.overrides[o.substr(0, eq)] = sev;
  }
  for (const std::string& file : args.files) remember_gltf_inputs(file);  // -o must not replace one, nor a buffer of one
  if (!args.output.empty()) {
    try {
      check_output_against_inputs(args.output);
    } catch (const Error& e) {
      return report_failure(e);
    }
  }
  const bool fail_on_warning = args.fail_on == "warning";
  bool unreadable = false, failed = false;
  std::vector<LintResult> reports;
  for (const std::string& file : args.files) {
    const auto t0 = std::chrono::steady_clock::now();
    LintResult r;
    try {
      r = lint_file(file, options);
    } catch (const std::exception& e) {
      report_error(std::string("lint: ") + e.what(), 2);
      unreadable = true;
      continue;
    }
    const bool file_failed = r.all_counts[0] > 0 || (fail_on_warning && r.all_counts[1] > 0);
    failed = failed || file_failed;
    if (args.format == "text") {
      std::fputs(r.text.c_str(), stdout);
      std::printf("%s\n", lint_summary_line(r, file_failed).c_str());
    }
    reports.push_back(std::move(r));
    if (global.verbose)
      std::fprintf(stderr, "lint: %s: %.3f s\n", file.c_str(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const std::string out = lint_report_json(reports);
  if (args.format == "json") std::printf("%s\n", out.c_str());
  if (!args.output.empty()) {
    try {
      write_text_file(args.output, out + "\n");
      log_line(global, "wrote " + args.output);
    } catch (const Error& e) {
      return report_error(e.what(), 2);
    }
  }
  return finish_stdout(unreadable ? 2 : failed ? 1 : 0);
}

}  // namespace tsk::cli
