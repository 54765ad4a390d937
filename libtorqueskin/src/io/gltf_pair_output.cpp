#include "io/gltf_pair_output.h"

#include <torqueskin/types.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "io/input_identity.h"
#include "io/output_file.h"

namespace tsk {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxOldGltfBytes = 64u << 20;  // a larger .gltf is not ours; its buffers stay

// FNV-1a, 64 bits: names the buffer by its bytes, so equal contents share a name.
std::string content_tag(const std::vector<uint8_t>& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (const uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

bool names_regular_file(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Buffer names this writer gives outputs with `stem`: STEM.bin or STEM-<16 hex>.bin.
bool is_our_buffer_name(const std::string& name, const std::string& stem) {
  if (name == stem + ".bin") return true;
  if (name.size() != stem.size() + 1 + 16 + 4 || name.compare(0, stem.size() + 1, stem + "-") != 0) return false;
  if (name.compare(name.size() - 4, 4, ".bin") != 0) return false;
  for (size_t i = stem.size() + 1; i < name.size() - 4; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

// The plain-file buffer URIs of the .gltf about to be replaced (not read as an input: it is the output).
std::vector<std::string> old_buffer_names(const fs::path& gltf) {
  std::error_code ec;
  if (!names_regular_file(gltf) || fs::file_size(gltf, ec) > kMaxOldGltfBytes || ec) return {};
  std::ifstream in(gltf, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const ojson doc = ojson::parse(text.str(), nullptr, false);
  std::vector<std::string> names;
  if (!doc.is_object() || !doc.contains("buffers") || !doc["buffers"].is_array()) return names;
  for (const auto& b : doc["buffers"])
    if (b.is_object() && b.contains("uri") && b["uri"].is_string()) names.push_back(b["uri"].get<std::string>());
  return names;
}

}  // namespace

void write_gltf_pair(const std::string& gltf_path, ojson json, const std::vector<uint8_t>& bin) {
  const fs::path gltf(gltf_path);
  const fs::path folder = gltf.parent_path();
  const std::string stem = gltf.stem().string();
  const fs::path plain_bin = folder / (stem + ".bin");
  check_output_against_inputs(gltf_path);  // the .gltf, and the plain .bin a user expects beside it
  const bool replacing = names_regular_file(gltf) || names_regular_file(plain_bin);
  const std::string bin_name = replacing ? stem + "-" + content_tag(bin) + ".bin" : stem + ".bin";
  const std::vector<std::string> previous = replacing ? old_buffer_names(gltf) : std::vector<std::string>{};

  json["buffers"][0]["uri"] = bin_name;
  write_output_file((folder / bin_name).string(), std::string(bin.begin(), bin.end()));
  write_output_file(gltf_path, json.dump(2) + "\n");

  for (const std::string& name : previous) {
    const fs::path old_bin = folder / name;
    if (name == bin_name || !is_our_buffer_name(name, stem) || !input_file_at(old_bin.string()).empty()) continue;
    ::unlink(old_bin.c_str());  // the new pair is in place; the old buffer is no longer named
  }
}

}  // namespace tsk
