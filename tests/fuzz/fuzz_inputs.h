// What the loader fuzzers share: a small valid sample (a synthesized arm, its manifest, rig and
// examples, a fitted model and a pose) read once from TSK_FUZZ_BASE, and the input convention. The
// first byte of a fuzz input picks which of the sample's files the remaining bytes replace; every
// other file keeps its valid bytes, so the search reaches the stages behind the one it mutates.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace tsk_fuzz {

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot read %s (set TSK_FUZZ_BASE to the folder run_loader_fuzzers.sh prepares)\n", path.c_str());
    std::abort();
  }
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// TSK_FUZZ_BASE: the prepared folder (run_loader_fuzzers.sh): manifest.json, rig.glb, examples/000–00N.glb, model.glb, pose.glb.
inline const std::string& base_dir() {
  static const std::string dir = [] {
    const char* d = std::getenv("TSK_FUZZ_BASE");
    if (!d) {
      std::fprintf(stderr, "fuzz: set TSK_FUZZ_BASE to the folder run_loader_fuzzers.sh prepares\n");
      std::abort();
    }
    return std::string(d);
  }();
  return dir;
}

// Every file of the base folder (and its subfolders) by its path relative to it, as the loaders'
// readers ask for them ("rig.glb", "examples/000.glb").
inline std::map<std::string, std::string> load_files() {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(base_dir()))
    if (e.is_regular_file()) files[std::filesystem::relative(e.path(), base_dir()).generic_string()] = read_file(e.path().string());
  return files;
}

// Input: byte 0 picks the file (modulo the count of candidates), the rest are its new bytes.
struct Mutation {
  size_t target = 0;
  std::string bytes;
};

inline Mutation split_input(const uint8_t* data, size_t size, size_t candidates) {
  Mutation m;
  if (size == 0 || candidates == 0) return m;
  m.target = data[0] % candidates;
  m.bytes.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  return m;
}

}  // namespace tsk_fuzz
