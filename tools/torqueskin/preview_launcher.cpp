// `torqueskin preview`: exec torqueskin-preview, so only that process pays for loading OpenImageIO's
// ~260 shared libraries (docs/building.md).
#include "preview_launcher.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "commands.h"
#include "log.h"

extern char** environ;

namespace tsk::cli {

namespace fs = std::filesystem;

std::string preview_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path p = self.parent_path() / "torqueskin-preview";
  return fs::exists(p, ec) ? p.string() : "";
}

namespace {
std::vector<char*> argv_of(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}
}  // namespace

int run_preview_child(const std::vector<std::string>& args) {
  const std::string exe = preview_executable();
  if (exe.empty()) return -1;
  std::vector<char*> argv = argv_of(exe, args);
  pid_t pid = 0;
  if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_preview(const GlobalArgs& global, const PreviewArgs& args) {
  const std::string exe = preview_executable();
  if (exe.empty())
    return report_error(
        "preview: torqueskin-preview is not installed beside this executable (configure with Embree and OpenImageIO, TSK_BUILD_RENDER=ON)",
        2);
  std::vector<std::string> a;
  if (global.quiet) a.push_back("-q");
  a.insert(a.end(), args.args.begin(), args.args.end());
  std::vector<char*> argv = argv_of(exe, a);
  ::execv(exe.c_str(), argv.data());
  return report_error("preview: cannot run " + exe + ": " + std::strerror(errno), 2);
}

}  // namespace tsk::cli
