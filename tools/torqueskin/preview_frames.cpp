#include "preview_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "exit_status.h"

namespace tsk::cli {

namespace {

// A finite number spelled as the whole of `text`.
bool finite_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(value);
}

std::string seconds(double t) { return readable_number(t) + " s"; }

}  // namespace

std::vector<double> contact_sheet_times(const std::string& frames, const std::string& clip, double start, double end) {
  const std::string range = "clip '" + clip + "' runs from " + seconds(start) + " to " + seconds(end);
  if (frames.empty()) {
    if (!(end > start)) return {start};
    std::vector<double> t;
    for (int i = 0; i < 8; ++i) t.push_back(i == 7 ? end : start + (end - start) * i / 7.0);
    return t;
  }
  const size_t c1 = frames.find(':'), c2 = c1 == std::string::npos ? c1 : frames.find(':', c1 + 1);
  double a = 0, b = 0, step = 0;
  if (c2 == std::string::npos || frames.find(':', c2 + 1) != std::string::npos || !finite_number(frames.substr(0, c1), a) ||
      !finite_number(frames.substr(c1 + 1, c2 - c1 - 1), b) || !finite_number(frames.substr(c2 + 1), step))
    throw FileError("--frames: '" + frames + "' is not A:B:STEP (three numbers in seconds, e.g. 0:3:0.25)");
  if (!(step > 0)) throw FileError("--frames: the step " + readable_number(step) + " must be above 0");
  if (a > b) throw FileError("--frames: the range starts at " + seconds(a) + ", after its end " + seconds(b));
  // A millionth of the clip's length absorbs the decimal spelling of its key times.
  const double slack = 1e-6 * std::max(1.0, end - start);
  if (a < start - slack || b > end + slack) throw FileError("--frames: " + frames + " reaches outside the clip: " + range);
  const double count = std::floor((b - a) / step + 1e-9) + 1;
  if (count > static_cast<double>(kMaxContactPanels)) {
    // The smallest step that fits, rounded up to 3 significant digits (so that it does fit).
    const double fit = (b - a) / static_cast<double>(kMaxContactPanels - 1);
    char fits[32];
    for (double f = fit;; f *= 1.001) {
      std::snprintf(fits, sizeof fits, "%.3g", f);
      if (std::strtod(fits, nullptr) >= fit * (1 - 1e-9)) break;  // (the count allows steps 1e-9 short)
    }
    throw FileError("--frames: " + frames + " gives " + readable_number(count) + " panels; a contact sheet holds at most " +
                    std::to_string(kMaxContactPanels) + " (" + std::to_string(kContactColumns) + " per row): give a step of at least " +
                    fits + " s, or a shorter range");
  }
  std::vector<double> t;
  for (int i = 0; i < static_cast<int>(count); ++i) t.push_back(std::min(b, a + step * i));
  return t;
}

}  // namespace tsk::cli
