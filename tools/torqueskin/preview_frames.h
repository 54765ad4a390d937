// `preview --animation CLIP --frames A:B:STEP`: the times of a contact sheet's panels, A, A+STEP, ...
// up to B, read as `pose --frames` reads them (frame_range.h), within the clip's time range.
#pragma once
#include <string>
#include <vector>

namespace tsk::cli {

constexpr size_t kMaxContactPanels = 16;  // a 4 × 4 grid (kContactColumns per row)
constexpr int kContactColumns = 4;

// `frames` empty: 8 times spread evenly over [start, end], both included (one when the clip is a
// single instant). Throws tsk::FileError (a bad option, exit 2) for a malformed range, STEP ≤ 0, A > B, a range
// outside [start, end] (naming `clip` and its range) or more than kMaxContactPanels times (with a STEP
// that fits).
std::vector<double> contact_sheet_times(const std::string& frames, const std::string& clip, double start, double end);

}  // namespace tsk::cli
