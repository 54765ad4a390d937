// Running torqueskin-preview (the executable that links Embree and OpenImageIO) from the main CLI:
// `torqueskin preview` replaces itself with it; `eval --report` runs it as a child for its images.
#pragma once
#include <string>
#include <vector>

namespace tsk::cli {

// The torqueskin-preview beside this executable ("" when it was not built).
std::string preview_executable();

// Runs it with `args` and waits; returns its exit code, or -1 when it could not be started.
int run_preview_child(const std::vector<std::string>& args);

}  // namespace tsk::cli
