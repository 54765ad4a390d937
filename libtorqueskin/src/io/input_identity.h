// The files this process has read, by identity (device + inode), so that no output replaces one:
// the loaders remember each file they open, io/output_file checks each output against them.
#pragma once
#include <string>

namespace tsk {

// The remembered input that `path` is (through symlinks, hard links or `..`), or "" when none.
std::string input_file_at(const std::string& path);

}  // namespace tsk
