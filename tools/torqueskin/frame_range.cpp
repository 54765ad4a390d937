#include "frame_range.h"

#include <torqueskin/types.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tsk::cli {

namespace {

bool finite_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(value);
}

}  // namespace

std::vector<double> parse_frame_range(const std::string& text) {
  const std::string usage = "--frames: needs A:B:STEP in seconds (three finite numbers, B >= A, STEP > 0; got '" + text + "')";
  const size_t c1 = text.find(':');
  const size_t c2 = c1 == std::string::npos ? std::string::npos : text.find(':', c1 + 1);
  if (c2 == std::string::npos || text.find(':', c2 + 1) != std::string::npos) throw FileError(usage);
  double a = 0, b = 0, step = 0;
  if (!finite_number(text.substr(0, c1), a) || !finite_number(text.substr(c1 + 1, c2 - c1 - 1), b) ||
      !finite_number(text.substr(c2 + 1), step))
    throw FileError(usage);
  if (!(step > 0)) throw FileError("--frames: STEP must be greater than 0 (got '" + text + "')");
  if (b < a) throw FileError("--frames: B must not be before A (got '" + text + "')");
  const double span = (b - a) / step;
  if (!(span < static_cast<double>(kMaxFrames)))
    throw FileError("--frames: '" + text + "' makes more than " + std::to_string(kMaxFrames) +
                    " frames; use a larger STEP or a shorter range");
  const size_t count = static_cast<size_t>(std::floor(span + 1e-9)) + 1;
  if (count > kMaxFrames)
    throw FileError("--frames: '" + text + "' makes more than " + std::to_string(kMaxFrames) +
                    " frames; use a larger STEP or a shorter range");
  std::vector<double> times(count);
  for (size_t i = 0; i < count; ++i) times[i] = a + static_cast<double>(i) * step;
  return times;
}

std::string frame_file_name(size_t index, size_t count) {
  int digits = 4;
  for (size_t n = count > 0 ? count - 1 : 0; n >= 10000; n /= 10) ++digits;
  char name[40];
  std::snprintf(name, sizeof name, "frame_%0*zu.glb", digits, index);
  return name;
}

}  // namespace tsk::cli
