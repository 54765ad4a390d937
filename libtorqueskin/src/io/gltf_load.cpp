#include "io/gltf_load.h"

#include <torqueskin/types.h>
#include <tiny_gltf.h>

#include <filesystem>

namespace tsk {

namespace {
// Images are carried through untouched, never decoded: accept every image as-is.
bool keep_image_undecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

bool has_suffix(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}
}  // namespace

void load_gltf(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": file not found (check the path; manifest paths are relative to the manifest)");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_undecoded, nullptr);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  std::string err, warn;
  // Decide by content, not by name: a GLB starts with the magic "glTF".
  bool binary = has_suffix(path, ".glb");
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path + ": cannot open the file for reading");
    char magic[4] = {0, 0, 0, 0};
    const size_t got = std::fread(magic, 1, 4, f);
    std::fclose(f);
    binary = got == 4 && magic[0] == 'g' && magic[1] == 'l' && magic[2] == 'T' && magic[3] == 'F';
  }
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path) : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!warn.empty() && warnings) warnings->push_back(path + ": " + warn);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw Error(path + ": not a readable glTF 2.0 asset: " + (err.empty() ? std::string("unknown parse error") : err));
  }
}

}  // namespace tsk
