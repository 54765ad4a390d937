#include "io/input_identity.h"

#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <map>
#include <mutex>
#include <utility>

#include <sys/stat.h>

namespace tsk {

namespace {

using FileIdentity = std::pair<dev_t, ino_t>;

struct InputTable {
  std::mutex mutex;
  std::map<FileIdentity, std::string> path_of;  // the first path each input was read by
};

InputTable& inputs() {
  static InputTable table;
  return table;
}

}  // namespace

void remember_input_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  InputTable& t = inputs();
  const std::lock_guard<std::mutex> lock(t.mutex);
  t.path_of.emplace(FileIdentity{st.st_dev, st.st_ino}, path);
}

std::string input_file_at(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  InputTable& t = inputs();
  const std::lock_guard<std::mutex> lock(t.mutex);
  const auto it = t.path_of.find(FileIdentity{st.st_dev, st.st_ino});
  return it == t.path_of.end() ? std::string() : it->second;
}

void check_not_an_input(const std::string& path) {
  const std::string input = input_file_at(path);
  if (input.empty()) return;
  if (input == path) throw FileError(path + ": is an input of this command; writing it would destroy it, choose another output path");
  throw FileError(path + ": is the input " + input + " (the same file, through a link or another path); choose another output path");
}

}  // namespace tsk
