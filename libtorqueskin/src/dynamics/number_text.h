// Numbers in the dynamics' messages: at most 6 significant digits, as every message of the project.
#pragma once
#include <cstdio>
#include <string>

namespace tsk::dynamics {

inline std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace tsk::dynamics
