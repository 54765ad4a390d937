// Progress and log lines on stderr for the CLI (the library never prints). Progress is shown only
// when stderr is a terminal and --quiet is off; --verbose adds stage timings.
#pragma once
#include <cstdio>
#include <string>
#include <unistd.h>

#include "commands.h"

namespace tsk::cli {

inline bool stderr_is_terminal() { return ::isatty(2) != 0; }

inline void log_line(const GlobalArgs& g, const std::string& line) {
  if (!g.quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

inline void warn(const std::string& line) { std::fprintf(stderr, "warning: %s\n", line.c_str()); }

inline int report_error(const std::string& what, int code = 1) {
  std::fprintf(stderr, "error: %s\n", what.c_str());
  return code;
}

}  // namespace tsk::cli
