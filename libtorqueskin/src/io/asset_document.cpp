#include "io/asset_document.h"

#include "io/embed_images.h"
#include "io/gltf_guard.h"
#include "io/gltf_pair_output.h"
#include "io/meshopt_asset.h"
#include "io/meshopt_decode.h"
#include "util/json_message.h"

#include <torqueskin/types.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tsk {

namespace fs = std::filesystem;

namespace {

// Regular files only, size known before reading (io/gltf_guard.h).
std::string read_all(const std::string& path) { return read_regular_file(path, path + ": cannot open the file for reading"); }

uint32_t get32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Where EXT_meshopt_compression stands in doc[list], or -1.
int64_t name_position(const ojson& doc, const char* list) {
  if (!doc.contains(list) || !doc[list].is_array()) return -1;
  const ojson& names = doc[list];
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == kMeshoptExtension) return static_cast<int64_t>(i);
  return -1;
}

}  // namespace

std::vector<uint8_t> decode_base64(const std::string& text, const std::string& what) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  std::vector<uint8_t> out;
  out.reserve(text.size() * 3 / 4);
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=' || c == '\n' || c == '\r') continue;
    const int v = value(c);
    if (v < 0) throw Error(what + ": invalid base64 character in a data URI");
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

AssetDocument load_asset_document(const std::string& path) {
  AssetDocument doc;
  doc.source_dir = fs::path(path).parent_path().string();
  const std::string bytes = read_all(path);
  check_gltf_bytes(bytes, path, doc.source_dir, disk_guard_source());  // before anything parses or allocates
  std::string json_text;
  std::string glb_bin;
  bool has_glb_bin = false;
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
    if (bytes.size() < 20) throw Error(path + ": GLB header is truncated");
    const uint32_t total = get32(bytes, 8);
    if (total > bytes.size())
      throw Error(path + ": GLB header says " + std::to_string(total) + " bytes but the file has " + std::to_string(bytes.size()));
    size_t at = 12;
    bool first = true;
    while (at + 8 <= total) {
      const uint32_t len = get32(bytes, at), type = get32(bytes, at + 4);
      if (at + 8 + static_cast<size_t>(len) > total)
        throw Error(path + ": GLB chunk at byte " + std::to_string(at) + " runs past the end of the file");
      if (first && type != 0x4E4F534Au) throw Error(path + ": the first GLB chunk must be JSON");
      if (type == 0x4E4F534Au) json_text = bytes.substr(at + 8, len);
      if (type == 0x004E4942u && !has_glb_bin) {
        glb_bin = bytes.substr(at + 8, len);
        has_glb_bin = true;
      }
      first = false;
      at += 8 + static_cast<size_t>(len);
    }
  } else {
    json_text = bytes;
  }
  try {
    doc.json = ojson::parse(json_text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number such as 1e400
    throw Error(path + ": the glTF JSON does not parse: " + without_json_tags(e.what()));
  }
  if (!doc.json.is_object()) throw Error(path + ": the glTF JSON must be an object");
  // Merge every buffer into one, 16-byte aligned, and rebase the views.
  std::vector<size_t> base;
  if (doc.json.contains("buffers")) {
    const ojson& buffers = doc.json["buffers"];
    std::vector<std::string> datas;
    for (size_t i = 0; i < buffers.size(); ++i) {
      std::string data;
      const std::string what = path + ": /buffers/" + std::to_string(i);
      if (buffers[i].contains("uri")) {
        const std::string uri = buffers[i]["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
          const size_t comma = uri.find(',');
          if (comma == std::string::npos) throw Error(what + ": malformed data URI");
          const auto d = decode_base64(uri.substr(comma + 1), what);
          data.assign(d.begin(), d.end());
        } else {
          data = read_all(resolve_external_uri(uri, doc.source_dir, what + "/uri", true));  // percent-decoded, as tinygltf reads it
        }
      } else if (i == 0 && has_glb_bin) {
        data = glb_bin;
      } else if (is_meshopt_fallback_buffer(buffers[i])) {
        datas.emplace_back();  // no bytes: its views are decoded below
        continue;
      } else {
        throw Error(what + ": has no uri and is not the GLB binary chunk");
      }
      const size_t len = buffers[i].value("byteLength", static_cast<size_t>(0));
      if (data.size() < len)
        throw Error(what + ": byteLength is " + std::to_string(len) + " but only " + std::to_string(data.size()) + " bytes are there");
      data.resize(len);
      datas.push_back(std::move(data));
    }
    // An output written from this document is uncompressed (it may still be quantized) unless its writer
    // asks save_asset_document to compress again: remember how.
    if (uses_meshopt(doc.json)) {
      doc.meshopt_used_at = name_position(doc.json, "extensionsUsed");
      doc.meshopt_required_at = name_position(doc.json, "extensionsRequired");
      decode_meshopt_buffers(doc.json, datas, path, true, &doc.meshopt_views);
    }
    for (const std::string& data : datas) {
      while (doc.bin.size() % 16 != 0) doc.bin.push_back(0);
      base.push_back(doc.bin.size());
      doc.bin.insert(doc.bin.end(), data.begin(), data.end());
    }
  }
  if (doc.json.contains("bufferViews"))
    for (auto& view : doc.json["bufferViews"]) {
      const size_t b = view.value("buffer", static_cast<size_t>(0));
      if (b >= base.size()) throw Error(path + ": a bufferView names buffer " + std::to_string(b) + ", which does not exist");
      view["buffer"] = 0;
      view["byteOffset"] = view.value("byteOffset", static_cast<size_t>(0)) + base[b];
    }
  ojson merged = ojson::object();
  if (!base.empty() && doc.json["buffers"][0].contains("name")) merged["name"] = doc.json["buffers"][0]["name"];
  merged["byteLength"] = doc.bin.size();
  doc.json["buffers"] = ojson::array({merged});
  embed_external_images(doc, path);
  return doc;
}

MeshoptEncodeSummary save_asset_document(AssetDocument doc, const std::string& path, const AssetSaveOptions& options) {
  MeshoptEncodeSummary summary;
  summary.bytes_before = summary.bytes_after = doc.bin.size();
  if (options.meshopt && !doc.meshopt_views.empty())
    summary = encode_meshopt_buffers(doc.json, doc.bin, doc.meshopt_views, doc.meshopt_used_at, doc.meshopt_required_at);
  while (doc.bin.size() % 4 != 0) doc.bin.push_back(0);
  doc.json["buffers"][0]["byteLength"] = doc.bin.size();
  const std::string ext = lower_ext(path);
  if (ext == ".glb") {
    doc.json["buffers"][0].erase("uri");
    write_glb_atomic(path, doc.json, doc.bin);
  } else if (ext == ".gltf") {
    write_gltf_pair(path, std::move(doc.json), doc.bin);
  } else {
    throw FileError(path + ": the output must end in .glb or .gltf");
  }
  return summary;
}

}  // namespace tsk
