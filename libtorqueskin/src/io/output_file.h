// The one writer of output files (see <torqueskin/output_safety.h>): checked against the inputs,
// atomic for regular files, direct for devices and pipes, errors named, temporaries cleaned up.
#pragma once
#include <torqueskin/output_safety.h>

#include <string>

namespace tsk {

// The library's historical name for write_output_file.
inline void write_file_atomic(const std::string& path, const std::string& bytes) { write_output_file(path, bytes); }

// "PATH: cannot write (REASON); ..." for errno `error_number`, with what to do for the usual causes.
std::string write_failure_message(const std::string& path, int error_number);

}  // namespace tsk
