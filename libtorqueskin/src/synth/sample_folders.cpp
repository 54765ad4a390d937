#include "synth/sample_folders.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <vector>

namespace tsk::synth {

namespace fs = std::filesystem;

void make_sample_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) throw Error(p.string() + ": cannot create the output folder (" + ec.message() + ")");
}

void remove_stale_examples(const fs::path& folder, const std::set<std::string>& keep) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= 4 || name.substr(name.size() - 4) != ".glb") continue;
    const std::string stem = name.substr(0, name.size() - 4);
    if (!std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    if (!keep.count(name)) stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove(p, ec);
}

}  // namespace tsk::synth
