#include "preview_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "exit_status.h"
#include "frame_range.h"

namespace tsk::cli {

namespace {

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
  std::vector<double> t = parse_frame_range(frames);  // the syntax and bounds of `pose --frames`
  // A millionth of the clip's length absorbs the decimal spelling of its key times.
  const double slack = 1e-6 * std::max(1.0, end - start);
  if (t.front() < start - slack || t.back() > end + slack) throw FileError("--frames: " + frames + " reaches outside the clip: " + range);
  if (t.size() > kMaxContactPanels) {
    // The smallest step that fits, rounded up to 3 significant digits (so that it does fit).
    const double fit = (t.back() - t.front()) / static_cast<double>(kMaxContactPanels - 1);
    char fits[32];
    for (double f = fit;; f *= 1.001) {
      std::snprintf(fits, sizeof fits, "%.3g", f);
      if (std::strtod(fits, nullptr) >= fit * (1 - 1e-9)) break;  // (the count allows steps 1e-9 short)
    }
    throw FileError("--frames: " + frames + " gives " + std::to_string(t.size()) + " panels; a contact sheet holds at most " +
                    std::to_string(kMaxContactPanels) + " (" + std::to_string(kContactColumns) + " per row): give a step of at least " +
                    fits + " s, or a shorter range");
  }
  return t;
}

}  // namespace tsk::cli
