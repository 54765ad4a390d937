#include "exit_status.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>

namespace tsk::cli {

int report_failure(const Error& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return dynamic_cast<const FileError*>(&e) != nullptr ? 2 : 1;
}

int finish_stdout(int rc) {
  errno = 0;
  if (std::fflush(stdout) == 0 && std::ferror(stdout) == 0) return rc;
  const int error = errno != 0 ? errno : EIO;
  std::fprintf(stderr, "error: standard output: cannot write (%s); the output is incomplete: free some space or send it elsewhere\n",
               std::strerror(error));
  return 2;
}

std::string describe_unexpected(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e) != nullptr)
    return "out of memory: the input needs more memory than this machine has; try a smaller input or a machine with more memory";
  if (const auto* fe = dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {
    const std::string path = fe->path1().string();
    return (path.empty() ? std::string("a path is empty") : path) + ": " + fe->code().message() + "; check the path";
  }
  const std::string text = e.what();
  const size_t tag_end = text.find("] ");
  if (text.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos)  // nlohmann's, from JSON no check caught
    return "an input holds a JSON value this command cannot use (" + text.substr(tag_end + 2) +
           "); check the files named on the command line with `torqueskin lint` or against README's manifest format";
  return "internal error (" + text + "); please report it with the command line";
}

std::string readable_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace tsk::cli
