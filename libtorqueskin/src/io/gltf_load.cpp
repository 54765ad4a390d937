#include "io/gltf_load.h"

#include <torqueskin/load_policy.h>
#include <torqueskin/types.h>
#include <tiny_gltf.h>

#include "io/gltf_guard.h"
#include "io/meshopt_asset.h"
#include "util/json_message.h"

#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

namespace tsk {

namespace {
// Images are carried through untouched, never decoded: accept every image as-is.
bool keep_image_undecoded(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}
}  // namespace

// tinygltf decodes KHR_draco_mesh_compression into new buffers but (a) labels each new bufferView
// with the Draco attribute's own stride and offset, although it writes the values tightly packed in
// the accessor's component type from byte 0 (JOINTS_0 stored by Draco as 32-bit, read as uint16: the
// legacy 2017 files), (b) ignores a failed decode, leaving accessors without data (which would read as
// zeros), and (c) decodes a bufferView shared by two primitives only for the first. Decoded counts
// replace the JSON's (they differ in the legacy files: RiggedFigure 370 -> 367), which is what we want.
void repair_draco_decoding(tinygltf::Model& model, const std::string& path) {
  struct Decoded {
    int view = -1, count = 0;
  };
  std::map<std::pair<int, std::string>, Decoded> decoded;  // (compressed bufferView, attribute) -> data
  std::vector<char> fixed(model.bufferViews.size(), 0);
  // A decoded view is the only view of its own buffer, which it fills; an uncompressed fallback view
  // (allowed by the extension, used when decoding fails) is left as the file describes it.
  std::vector<int> views_of_buffer(model.buffers.size(), 0);
  for (const auto& v : model.bufferViews)
    if (v.buffer >= 0 && v.buffer < static_cast<int>(views_of_buffer.size())) ++views_of_buffer[v.buffer];
  auto is_decoded = [&](int view) {
    const auto& v = model.bufferViews[view];
    return v.buffer >= 0 && v.buffer < static_cast<int>(model.buffers.size()) && views_of_buffer[v.buffer] == 1 &&
           model.buffers[v.buffer].uri.empty() && model.buffers[v.buffer].data.size() == v.byteLength;
  };
  for (size_t m = 0; m < model.meshes.size(); ++m)
    for (size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      auto& prim = model.meshes[m].primitives[p];
      auto ext = prim.extensions.find("KHR_draco_mesh_compression");
      if (ext == prim.extensions.end()) continue;
      const std::string where = path + ": /meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
      const auto& bv = ext->second.Get("bufferView");
      const auto& attrs = ext->second.Get("attributes");
      if (!bv.IsInt() || !attrs.IsObject())
        throw Error(where + "/extensions/KHR_draco_mesh_compression: needs an integer bufferView and an attributes object");
      const int source = bv.Get<int>();
      std::vector<std::pair<std::string, int>> wanted;  // accessor of each compressed attribute, and the indices
      for (const auto& key : attrs.Keys()) {
        auto it = prim.attributes.find(key);
        if (it == prim.attributes.end())
          throw Error(where + "/extensions/KHR_draco_mesh_compression/attributes/" + key + ": the primitive has no such attribute");
        wanted.emplace_back(key, it->second);
      }
      if (prim.indices >= 0) wanted.emplace_back("(indices)", prim.indices);
      for (const auto& [key, acc_index] : wanted) {
        if (acc_index < 0 || acc_index >= static_cast<int>(model.accessors.size()))
          throw Error(where + ": " + key + " names an accessor that does not exist");
        auto& acc = model.accessors[acc_index];
        const auto id = std::make_pair(source, key);
        if (acc.bufferView < 0) {
          auto d = decoded.find(id);
          if (d == decoded.end())
            throw Error(where + ": the Draco data (bufferView " + std::to_string(source) + ") could not be decoded for " + key +
                        "; re-export the asset without Draco or with a current encoder");
          acc.bufferView = d->second.view;  // a compressed bufferView shared with an earlier primitive
          acc.count = d->second.count;
          acc.byteOffset = 0;
          continue;
        }
        decoded.emplace(id, Decoded{acc.bufferView, static_cast<int>(acc.count)});
        if (acc.bufferView >= static_cast<int>(fixed.size()) || !is_decoded(acc.bufferView)) continue;
        if (!fixed[acc.bufferView]) {
          model.bufferViews[acc.bufferView].byteStride = 0;  // tightly packed, as decoded
          model.bufferViews[acc.bufferView].byteOffset = 0;
          fixed[acc.bufferView] = 1;
        }
        acc.byteOffset = 0;
      }
    }
}

namespace {

// External buffers for the meshopt decoder (io/meshopt_asset.h): uri, "NAME: /buffers/i/uri" -> bytes.
using UriReader = std::function<std::string(const std::string&, const std::string&)>;

// tinygltf's own file access on disk, hardened like the rest (io/gltf_guard.h): only regular files,
// size known first, nothing outside the asset's folder unless external URIs are allowed. Buffers are
// checked before tinygltf runs; images (read by tinygltf, never decoded) that fail here only lose
// their bytes: tinygltf warns and keeps the URI.
struct DiskFs {
  std::string base_dir;
};
bool disk_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}
std::string disk_expand(const std::string& path, void*) { return path; }
bool disk_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  try {
    if (!allow_external_uris()) {
      const auto* d = static_cast<const DiskFs*>(user);
      const std::filesystem::path base(d->base_dir.empty() ? std::string(".") : d->base_dir);
      const std::string rel = std::filesystem::path(path).lexically_relative(base).generic_string();
      resolve_external_uri(rel.empty() ? path : rel, d->base_dir, path, true);
    }
    const std::string bytes = read_regular_file(path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const std::exception& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}
bool disk_no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
UriReader disk_uri_reader(const std::string& dir) {
  return [dir](const std::string& uri, const std::string& where) {
    return read_regular_file(resolve_external_uri(uri, dir, where, true), where + ": file not found ('" + uri + "')");
  };
}

// The JSON chunk of a GLB whose structure check_gltf_bytes has passed ("" if it is somehow absent).
std::string glb_json_chunk(const std::string& glb) {
  if (glb.size() < 20) return {};
  uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);
  if (length > glb.size() - 20) return {};
  return glb.substr(20, length);
}

// The one path into tinygltf: `bytes` have passed check_gltf_bytes. An EXT_meshopt_compression
// asset is decoded into a plain GLB first (tinygltf would refuse its uri-less fallback buffer).
void parse_checked(const std::string& original, const std::string& name, const std::string& dir, tinygltf::Model& model,
                   std::vector<std::string>* warnings, const tinygltf::FsCallbacks& fs, const UriReader& read_uri, std::string* json_text) {
  if (original.size() > 0xFFFFFFFFull) throw Error(name + ": is larger than 4 GiB, more than glTF loaders read");
  const std::optional<std::string> decoded = decode_meshopt_glb(original, name, read_uri);
  const std::string& bytes = decoded ? *decoded : original;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_undecoded, nullptr);
  loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
  loader.SetFsCallbacks(fs);
  const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       static_cast<unsigned int>(bytes.size()), dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), dir);
  if (!warn.empty() && warnings) warnings->push_back(name + ": " + warn);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw Error(name + ": not a readable glTF 2.0 asset: " + (err.empty() ? std::string("unknown parse error") : without_json_tags(err)) +
                "; export it again (torqueskin lint " + name + " says more)");
  }
  repair_draco_decoding(model, name);
  if (json_text) *json_text = binary ? glb_json_chunk(bytes) : bytes;
}

void load_gltf_at(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings, std::string* json_text) {
  const std::string bytes =
      read_regular_file(path, path + ": file not found (check the path; manifest paths are relative to the manifest)");
  // The folder tinygltf joins URIs to, as its LoadXFromFile computes it.
  const size_t slash = path.find_last_of("/\\");
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash);
  check_gltf_bytes(bytes, path, dir, disk_guard_source());
  DiskFs disk{dir};
  parse_checked(bytes, path, dir, model, warnings, tinygltf::FsCallbacks{disk_exists, disk_expand, disk_read, disk_no_write, &disk},
                disk_uri_reader(dir), json_text);
}

}  // namespace

void load_gltf(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings) {
  load_gltf_at(path, model, warnings, nullptr);
}

void load_gltf_with_json(const std::string& path, tinygltf::Model& model, std::vector<std::string>* warnings, std::string& json_text) {
  load_gltf_at(path, model, warnings, &json_text);
}

namespace {

// tinygltf's file access routed to a caller's reader (load_gltf_from_memory).
struct ReaderFs {
  const std::function<std::string(const std::string&)>* read;
  std::map<std::string, std::optional<std::string>> cache;  // normalised path -> bytes (nullopt: missing)
  const std::optional<std::string>& get(const std::string& path) {
    const std::string key = std::filesystem::path(path).lexically_normal().generic_string();
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    std::optional<std::string> bytes;
    try {
      bytes = (*read)(key);
    } catch (const std::exception&) {
      bytes.reset();
    }
    return cache.emplace(key, std::move(bytes)).first->second;
  }
};
bool reader_exists(const std::string& path, void* user) { return static_cast<ReaderFs*>(user)->get(path).has_value(); }
std::string reader_expand(const std::string& path, void*) { return path; }
bool reader_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto& bytes = static_cast<ReaderFs*>(user)->get(path);
  if (!bytes) {
    if (err) *err += "external file " + path + " cannot be read\n";
    return false;
  }
  out->assign(bytes->begin(), bytes->end());
  return true;
}
bool reader_no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

}  // namespace

void load_gltf_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir, tinygltf::Model& model,
                           std::vector<std::string>* warnings, const std::function<std::string(const std::string&)>* read_file,
                           std::string* json_text) {
  if (read_file) {
    ReaderFs fs{read_file, {}};
    GuardSource source;
    source.on_disk = false;
    source.size_of = [&fs](const std::string& path, uint64_t& size) {
      const auto& b = fs.get(path);
      if (!b) return false;
      size = b->size();
      return true;
    };
    check_gltf_bytes(bytes, name, base_dir, source);
    const UriReader read_uri = [&fs, &base_dir](const std::string& uri, const std::string& where) {
      const auto& b = fs.get(resolve_external_uri(uri, base_dir, where, false));
      if (!b) throw Error(where + ": the file '" + uri + "' cannot be read");
      return *b;
    };
    parse_checked(bytes, name, base_dir, model, warnings,
                  tinygltf::FsCallbacks{reader_exists, reader_expand, reader_read, reader_no_write, &fs}, read_uri, json_text);
    return;
  }
  std::string dir = base_dir;
  std::error_code ec;
  const std::string abs_dir = std::filesystem::absolute(dir.empty() ? std::string(".") : dir, ec).string();
  if (!ec) dir = abs_dir;
  check_gltf_bytes(bytes, name, dir, disk_guard_source());
  DiskFs disk{dir};
  parse_checked(bytes, name, dir, model, warnings, tinygltf::FsCallbacks{disk_exists, disk_expand, disk_read, disk_no_write, &disk},
                disk_uri_reader(dir), json_text);
}

}  // namespace tsk
