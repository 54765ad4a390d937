// check_distinct_outputs (<torqueskin/output_safety.h>): a command that writes several files (eval's
// CSV and report, the report's images) must not write two of them to one file.
#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <filesystem>
#include <map>

#include <sys/stat.h>

namespace tsk {

namespace {

// Where a write to `path` lands: the existing file's device and inode (a link or `..` reaches the
// same), else the path with its folder's links resolved.
std::string landing_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, ec);
  return "path " + (ec ? path : resolved.string());
}

}  // namespace

void check_distinct_outputs(const std::vector<std::string>& paths) {
  std::map<std::string, std::string> first_of;
  for (const std::string& path : paths) {
    const auto [it, fresh] = first_of.emplace(landing_identity(path), path);
    if (!fresh)
      throw FileError(path + ": is the same file as " + it->second +
                      " (through a link or another path), which this command also writes; choose distinct output paths");
  }
}

}  // namespace tsk
