#include "io/output_file.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/input_identity.h"
#include "io/temp_file_registry.h"

namespace tsk {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Writes all of `bytes` to `fd`; returns 0 or the errno of the failure (a short write is ENOSPC).
int write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return ENOSPC;
    done += static_cast<size_t>(n);
  }
  return 0;
}

// A device, FIFO or socket that exists: written in place (renaming over it would replace the node).
void write_in_place(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(write_failure_message(path, errno));
  const int write_error = write_all(fd, bytes);
  const int close_error = ::close(fd) == 0 ? 0 : errno;
  if (write_error != 0 || close_error != 0)
    throw FileError(write_failure_message(path, write_error != 0 ? write_error : close_error) + "; the output is incomplete");
}

// Where a regular-file output really lands: symlinks resolved, so the rename replaces the file
// the link names rather than the link.
std::string landing_path(const std::string& path) {
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  return ec ? path : resolved.string();
}

// Unique per process and call, so concurrent writers of one output never share a temporary.
std::string next_temp_path(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  return target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// A registered temporary that removes itself unless published.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)), slot_(register_temp_file(path_)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!published_) ::unlink(path_.c_str());
    unregister_temp_file(slot_);
  }
  const std::string& path() const { return path_; }
  void mark_published() { published_ = true; }

 private:
  std::string path_;
  int slot_;
  bool published_ = false;
};

void write_through_temp(const std::string& target, const std::string& shown, const std::string& bytes) {
  TempFile temp(next_temp_path(target));
  const int fd = ::open(temp.path().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw FileError(write_failure_message(shown, errno));
  int error = write_all(fd, bytes);
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) throw FileError(write_failure_message(shown, error) + "; nothing was written");
  check_not_an_input(shown);  // again at the last moment: the target may have changed
  if (::rename(temp.path().c_str(), target.c_str()) != 0) throw FileError(write_failure_message(shown, errno));
  temp.mark_published();
}

}  // namespace

std::string write_failure_message(const std::string& path, int error_number) {
  std::string what = path + ": cannot write (" + std::strerror(error_number) + ")";
  if (error_number == ENOSPC || error_number == EDQUOT || error_number == EFBIG)
    what += "; free some space or write to another disk";
  else if (error_number == EACCES || error_number == EPERM || error_number == EROFS)
    what += "; choose a folder you can write to";
  else if (error_number == ENOENT || error_number == ENOTDIR)
    what += "; create the folder first";
  return what;
}

void check_output_path(const std::string& path, const std::string& option, const std::vector<std::string>& extensions) {
  const std::string named = (option.empty() ? "" : option + " ") + path;
  if (path.empty()) throw FileError((option.empty() ? "" : option + ": ") + "the output path is empty; give a file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw FileError(named + ": is a folder; give a file name inside it");
  if (!extensions.empty()) {
    const std::string ext = lower(fs::path(path).extension().string());
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
      std::string list;
      for (const std::string& e : extensions) list += (list.empty() ? "" : " or ") + e;
      throw FileError(named + ": the output must end in " + list + " (the extension picks the format)");
    }
  }
  const fs::path folder = fs::path(path).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw FileError(named + ": the folder " + folder.string() + " does not exist; create it first");
}

void check_output_against_inputs(const std::string& path) {
  check_not_an_input(path);
  const fs::path p(path);
  if (lower(p.extension().string()) != ".gltf") return;
  const std::string sidecar = (p.parent_path() / (p.stem().string() + ".bin")).string();
  const std::string input = input_file_at(sidecar);
  if (!input.empty())
    throw FileError(path + ": a .gltf output writes its buffer beside it as " + sidecar + ", which is the input " + input +
                    "; choose another output name");
}

void write_output_file(const std::string& path, const std::string& bytes) {
  if (path.empty()) throw FileError("the output path is empty; give a file name");
  check_not_an_input(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw FileError(path + ": is a folder; give a file name inside it");
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return write_in_place(path, bytes);
  write_through_temp(landing_path(path), path, bytes);
}

std::string make_temp_file_path(const std::string& path) {
  // The extension stays last: image writers pick the format by it.
  std::string temp = next_temp_path(landing_path(path)) + fs::path(path).extension().string();
  register_temp_file(temp);
  return temp;
}

void publish_temp_file(const std::string& temp_path, const std::string& path) {
  check_not_an_input(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    const std::string bytes = [&] {
      std::string b;
      const int fd = ::open(temp_path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) throw FileError(write_failure_message(path, errno));
      char chunk[65536];
      for (ssize_t n; (n = ::read(fd, chunk, sizeof chunk)) > 0;) b.append(chunk, static_cast<size_t>(n));
      ::close(fd);
      return b;
    }();
    discard_temp_file(temp_path);
    return write_in_place(path, bytes);
  }
  if (::rename(temp_path.c_str(), landing_path(path).c_str()) != 0) {
    const int error = errno;
    discard_temp_file(temp_path);
    throw FileError(write_failure_message(path, error));
  }
  unregister_temp_file(temp_path);
}

void discard_temp_file(const std::string& temp_path) {
  ::unlink(temp_path.c_str());
  unregister_temp_file(temp_path);
}

}  // namespace tsk
