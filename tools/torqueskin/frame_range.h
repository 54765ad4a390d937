// --frames A:B:STEP (pose --animation): the sample times A, A + STEP, ... up to B (inclusive, to a
// 1e-9 STEP tolerance), and the deterministic file name of each frame.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace tsk::cli {

constexpr size_t kMaxFrames = 100000;  // a typo (STEP 0.0001 for 0.1) must not write a million files

// Throws tsk::FileError (a bad option, exit 2) naming --frames for anything but three finite numbers
// with B >= A, STEP > 0 and at most kMaxFrames frames.
std::vector<double> parse_frame_range(const std::string& text);

// "frame_0000.glb", ...: at least 4 digits, more when `count` needs them, so names sort in time order.
std::string frame_file_name(size_t index, size_t count);

}  // namespace tsk::cli
