// The codes `torqueskin lint` can report: the Khronos glTF-Validator's codes (same names, same default
// severities) for what it also checks, TSK_* for the TSK_torque_skinning extension and the checks the
// validator lacks. One table, so the report, the --ignore/--only/--override options and
// docs/lint-codes.md cannot drift apart (lint_test checks the document against it).
#pragma once
#include <string>
#include <vector>

namespace tsk::lint {

// The validator's numbering: 0 error, 1 warning, 2 info, 3 hint.
enum class Severity : int { Error = 0, Warning = 1, Info = 2, Hint = 3 };

const char* severity_name(Severity s);  // "error", "warning", "info", "hint"
// Accepts the names above (any case) or the digits 0..3.
bool parse_severity(const std::string& text, Severity& out);

struct CodeInfo {
  const char* code;
  Severity severity;    // default severity
  const char* meaning;  // one line: what is wrong
  const char* fix;      // one line: what to do about it
};

const std::vector<CodeInfo>& code_table();
// nullptr for a code that is not in the table.
const CodeInfo* find_code(const std::string& code);

}  // namespace tsk::lint
