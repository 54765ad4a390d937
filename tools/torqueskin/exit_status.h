// The CLI's one rule for exit codes and failure messages (README "Exit status"):
//   0  the command did what was asked;
//   1  an input was read and is wrong (bad JSON, glTF, manifest or pose file, hostile content, a
//      resource it references that is missing or refused), or lint found problems;
//   2  the command could not run: a bad option, a file that cannot be opened, read or written (missing,
//      not a regular file, no permission, disk full, standard output full), an output that would
//      replace an input, not enough memory.
#pragma once
#include <torqueskin/types.h>

#include <exception>
#include <string>

namespace tsk::cli {

// Prints "error: WHAT" and returns 2 for a tsk::FileError, 1 for any other tsk::Error.
int report_failure(const Error& e);

// Flushes standard output; when that fails (a full disk, a closed pipe) prints why and returns 2,
// else returns `rc`.
int finish_stdout(int rc);

// A failure that is not a tsk::Error, in words a user can act on (no library text such as
// "std::bad_alloc" or "filesystem error: ...").
std::string describe_unexpected(const std::exception& e);

// A number for messages: %g with 6 significant digits (never 300 digits for 1e300).
std::string readable_number(double value);

}  // namespace tsk::cli
