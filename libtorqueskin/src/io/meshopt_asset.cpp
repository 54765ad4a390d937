#include "io/meshopt_asset.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cstring>
#include <string_view>
#include <utility>

#include "io/asset_document.h"  // decode_base64
#include "io/meshopt_decode.h"

namespace tsk {

namespace {

constexpr const char* kRedo = "; the file is damaged or its encoder is broken: export it again (or without meshopt compression)";

bool index_of(const ojson& obj, const char* key, uint64_t& out) {
  if (!obj.is_object()) return false;
  auto it = obj.find(key);
  if (it == obj.end() || !it->is_number_integer() || it->get<int64_t>() < 0) return false;
  out = it->get<uint64_t>();
  return true;
}

void erase_name(ojson& doc, const char* list) {
  if (!doc.contains(list) || !doc[list].is_array()) return;
  ojson& names = doc[list];
  names.erase(std::remove(names.begin(), names.end(), ojson(kMeshoptExtension)), names.end());
  if (names.empty()) doc.erase(list);
}

uint32_t get32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

void put32(std::string& s, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

}  // namespace

bool uses_meshopt(const ojson& doc) {
  if (!doc.is_object() || !doc.contains("bufferViews") || !doc["bufferViews"].is_array()) return false;
  for (const ojson& v : doc["bufferViews"])
    if (has_meshopt_extension(v)) return true;
  return false;
}

void decode_meshopt_buffers(ojson& doc, std::vector<std::string>& buffers, const std::string& name, bool drop_declarations,
                            std::vector<MeshoptViewRecord>* records) {
  const std::string file = name + ": ";
  if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array()) return;
  if (!doc.contains("buffers")) doc["buffers"] = ojson::array();
  if (!doc["buffers"].is_array()) throw Error(file + "/buffers: must be an array" + kRedo);
  if (doc["buffers"].size() != buffers.size())
    throw Error(file + "/buffers: " + std::to_string(buffers.size()) + " buffers' bytes for " + std::to_string(doc["buffers"].size()) +
                " buffers (internal error; please report)");
  ojson& views = doc["bufferViews"];
  ojson& jbuffers = doc["buffers"];
  const size_t original = buffers.size();
  std::vector<char> fallback(original, 0);
  uint64_t real_bytes = 0;
  for (size_t b = 0; b < original; ++b) {
    fallback[b] = is_meshopt_fallback_buffer(jbuffers[b]);
    real_bytes += buffers[b].size();
  }
  // Overlapping views could each expand the same bytes: bound the sum too.
  const uint64_t budget = kMeshoptMaxExpansion * std::max<uint64_t>(real_bytes, 1);
  uint64_t decoded_total = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    ojson& v = views[i];
    const std::string ptr = "/bufferViews/" + std::to_string(i);
    if (!has_meshopt_extension(v)) {
      uint64_t b = 0;
      if (index_of(v, "buffer", b) && b < original && fallback[b] && buffers[b].empty())
        throw Error(file + ptr + "/buffer: names buffer " + std::to_string(b) +
                    ", an EXT_meshopt_compression fallback buffer without data, but the view is not compressed" + kRedo);
      continue;
    }
    MeshoptView mv;
    MeshoptProblem problem;
    if (!read_meshopt_view(v, original, mv, problem)) throw Error(file + ptr + problem.pointer + ": " + problem.message + kRedo);
    const std::string ext = ptr + "/extensions/" + kMeshoptExtension;
    if (fallback[mv.buffer])
      throw Error(file + ext + "/buffer: names buffer " + std::to_string(mv.buffer) +
                  ", a fallback buffer; compressed data must come from another buffer" + kRedo);
    const std::string& source = buffers[mv.buffer];
    if (mv.byte_offset > source.size() || mv.byte_length > source.size() - mv.byte_offset)
      throw Error(file + ext + "/byteLength: the compressed bytes (byteOffset " + std::to_string(mv.byte_offset) + ", byteLength " +
                  std::to_string(mv.byte_length) + ") run past the end of buffer " + std::to_string(mv.buffer) + " (" +
                  std::to_string(source.size()) + " bytes)" + kRedo);
    decoded_total += mv.decoded_size();
    if (decoded_total > budget)
      throw Error(file + ext + "/count: the compressed views decode to more than " + std::to_string(budget) + " bytes, " +
                  std::to_string(kMeshoptMaxExpansion) + " times the asset's " + std::to_string(real_bytes) +
                  " bytes of buffers; no valid meshopt data expands that much" + kRedo);
    std::string decoded(static_cast<size_t>(mv.decoded_size()), '\0');
    if (!decode_meshopt_view(mv, reinterpret_cast<const unsigned char*>(source.data()) + mv.byte_offset,
                             reinterpret_cast<unsigned char*>(decoded.data()), problem))
      throw Error(file + ptr + problem.pointer + ": " + problem.message + kRedo);
    buffers.push_back(std::move(decoded));  // after the decode: `source` refers into `buffers`
    if (records) records->push_back(MeshoptViewRecord{i, mv.mode, mv.filter, mv.count, mv.byte_stride});
    jbuffers.push_back(ojson{{"byteLength", mv.decoded_size()}});
    v["buffer"] = buffers.size() - 1;
    v.erase("byteOffset");
    v["extensions"].erase(kMeshoptExtension);
    if (v["extensions"].empty()) v.erase("extensions");
  }
  // Keep the buffers some view still reads, in their order.
  std::vector<int64_t> renumber(buffers.size(), -1);
  for (const ojson& v : views) {
    uint64_t b = 0;
    if (index_of(v, "buffer", b) && b < buffers.size()) renumber[b] = 0;
  }
  std::vector<std::string> kept;
  ojson kept_json = ojson::array();
  for (size_t b = 0; b < buffers.size(); ++b) {
    if (renumber[b] < 0) continue;
    renumber[b] = static_cast<int64_t>(kept.size());
    kept.push_back(std::move(buffers[b]));
    ojson j = std::move(jbuffers[b]);
    if (j.is_object() && j.contains("extensions") && j["extensions"].is_object()) {
      j["extensions"].erase(kMeshoptExtension);
      if (j["extensions"].empty()) j.erase("extensions");
    }
    kept_json.push_back(std::move(j));
  }
  for (ojson& v : views) {
    uint64_t b = 0;
    if (index_of(v, "buffer", b) && b < renumber.size()) v["buffer"] = renumber[b];
  }
  buffers = std::move(kept);
  doc["buffers"] = std::move(kept_json);
  if (drop_declarations) {
    erase_name(doc, "extensionsUsed");
    erase_name(doc, "extensionsRequired");
  }
}

namespace {

const char* mode_name(MeshoptMode m) {
  switch (m) {
    case MeshoptMode::Triangles: return "TRIANGLES";
    case MeshoptMode::Indices: return "INDICES";
    case MeshoptMode::Attributes: break;
  }
  return "ATTRIBUTES";
}

// The next offset at or after `at` with the same remainder modulo 16 as `old`.
size_t same_alignment(size_t at, size_t old) {
  const size_t want = old % 16;
  while (at % 16 != want) ++at;
  return at;
}

void insert_name(ojson& doc, const char* list, int64_t at) {
  if (!doc.contains(list) || !doc[list].is_array()) doc[list] = ojson::array();
  ojson& names = doc[list];
  if (std::find(names.begin(), names.end(), ojson(kMeshoptExtension)) != names.end()) return;
  const auto pos = static_cast<std::ptrdiff_t>(std::min<uint64_t>(static_cast<uint64_t>(std::max<int64_t>(at, 0)), names.size()));
  names.insert(names.begin() + pos, ojson(kMeshoptExtension));
}

}  // namespace

MeshoptEncodeSummary encode_meshopt_buffers(ojson& doc, std::vector<uint8_t>& bin, const std::vector<MeshoptViewRecord>& records,
                                            int64_t used_at, int64_t required_at) {
  MeshoptEncodeSummary summary;
  summary.bytes_before = summary.bytes_after = bin.size();
  if (records.empty() || !doc.contains("bufferViews") || !doc["bufferViews"].is_array() || !doc.contains("buffers") ||
      !doc["buffers"].is_array() || doc["buffers"].empty())
    return summary;
  ojson& views = doc["bufferViews"];
  // Every view must be in buffer 0 and inside `bin` (as load_asset_document leaves them); else nothing is moved.
  std::vector<std::pair<size_t, size_t>> range(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    uint64_t b = 0, offset = 0, length = 0;
    if (!index_of(views[i], "buffer", b) || b != 0 || !index_of(views[i], "byteLength", length)) return summary;
    index_of(views[i], "byteOffset", offset);
    if (offset > bin.size() || length > bin.size() - offset) return summary;
    range[i] = {static_cast<size_t>(offset), static_cast<size_t>(length)};
  }
  std::vector<std::string> encoded(views.size());
  std::vector<const MeshoptViewRecord*> record_of(views.size(), nullptr);
  for (const MeshoptViewRecord& r : records) {
    if (r.view >= views.size() || record_of[r.view]) {
      ++summary.left_plain;
      continue;
    }
    const ojson& v = views[r.view];
    uint64_t view_stride = 0;
    const bool has_stride = index_of(v, "byteStride", view_stride);
    // The view must still hold exactly count x stride bytes (a writer may have changed it since).
    const bool fits = r.stride > 0 && r.count > 0 && r.count <= range[r.view].second / r.stride &&
                      r.count * r.stride == range[r.view].second && (!has_stride || view_stride == r.stride);
    if (!fits || !encode_meshopt_view(r.mode, r.count, r.stride, bin.data() + range[r.view].first, encoded[r.view])) {
      encoded[r.view].clear();
      ++summary.left_plain;
      continue;
    }
    record_of[r.view] = &r;
  }
  if (std::all_of(encoded.begin(), encoded.end(), [](const std::string& e) { return e.empty(); })) return summary;
  std::vector<uint8_t> packed;
  size_t fallback_length = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    ojson& v = views[i];
    const auto [offset, length] = range[i];
    if (encoded[i].empty()) {
      packed.resize(same_alignment(packed.size(), offset), 0);
      v["byteOffset"] = packed.size();
      packed.insert(packed.end(), bin.begin() + static_cast<std::ptrdiff_t>(offset),
                    bin.begin() + static_cast<std::ptrdiff_t>(offset + length));
      continue;
    }
    const MeshoptViewRecord& r = *record_of[i];
    fallback_length = same_alignment(fallback_length, offset);
    packed.resize((packed.size() + 3) / 4 * 4, 0);
    ojson ext = ojson::object();
    ext["buffer"] = 0;
    ext["byteOffset"] = packed.size();
    ext["byteLength"] = encoded[i].size();
    ext["byteStride"] = r.stride;
    ext["mode"] = mode_name(r.mode);
    ext["count"] = r.count;
    packed.insert(packed.end(), encoded[i].begin(), encoded[i].end());
    v["buffer"] = 1;
    v["byteOffset"] = fallback_length;
    fallback_length += length;
    v["extensions"][kMeshoptExtension] = std::move(ext);
    ++summary.views;
    if (r.filter != MeshoptFilter::None) ++summary.unfiltered;
  }
  while (packed.size() % 4 != 0) packed.push_back(0);
  ojson& buffers = doc["buffers"];
  buffers[0]["byteLength"] = packed.size();
  ojson fallback = ojson::object();
  fallback["byteLength"] = fallback_length;
  fallback["extensions"][kMeshoptExtension]["fallback"] = true;
  buffers.erase(buffers.begin() + 1, buffers.end());
  buffers.push_back(std::move(fallback));
  insert_name(doc, "extensionsUsed", used_at);
  if (required_at >= 0) insert_name(doc, "extensionsRequired", required_at);
  bin = std::move(packed);
  summary.bytes_after = bin.size();
  return summary;
}

std::optional<std::string> decode_meshopt_glb(const std::string& bytes, const std::string& name,
                                              const std::function<std::string(const std::string&, const std::string&)>& read_uri) {
  const std::string file = name + ": ";
  // Where the JSON and BIN chunks are (the container has passed check_gltf_bytes); nothing is copied
  // unless the asset uses the extension: every other file costs one substring search.
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  std::string_view json_text(bytes), bin;
  bool has_bin = false;
  if (glb) {
    if (bytes.size() < 20) return std::nullopt;
    const size_t total = std::min<size_t>(get32(bytes, 8), bytes.size());
    size_t at = 12;
    for (bool first = true; at + 8 <= total; first = false) {
      const size_t len = get32(bytes, at), type = get32(bytes, at + 4);
      if (len > total - at - 8) break;
      if (first) json_text = std::string_view(bytes).substr(at + 8, len);
      if (!first && type == 0x004E4942u && !has_bin) {
        bin = std::string_view(bytes).substr(at + 8, len);
        has_bin = true;
      }
      at += 8 + len;
    }
  }
  constexpr const char* kKhr = "KHR_meshopt_compression";
  if (json_text.find(kMeshoptExtension) == std::string_view::npos && json_text.find(kKhr) == std::string_view::npos) return std::nullopt;
  ojson doc = ojson::parse(json_text.begin(), json_text.end(), nullptr, false);
  if (doc.is_discarded()) return std::nullopt;
  // Its bitstream version 1 and COLOR filter are newer than Debian's library: say so, not "bad buffer".
  if (doc.contains("bufferViews") && doc["bufferViews"].is_array())
    for (size_t i = 0; i < doc["bufferViews"].size(); ++i) {
      const ojson& v = doc["bufferViews"][i];
      if (v.is_object() && v.contains("extensions") && v["extensions"].is_object() && v["extensions"].contains(kKhr))
        throw Error(file + "/bufferViews/" + std::to_string(i) + "/extensions/" + kKhr + ": " + kKhr +
                    " is not read (libmeshoptimizer 0.18 decodes EXT_meshopt_compression only); compress with "
                    "`gltfpack -cc -ce ext` or `gltf-transform meshopt` instead");
    }
  if (!uses_meshopt(doc)) return std::nullopt;
  std::vector<std::string> buffers;
  if (doc.contains("buffers") && doc["buffers"].is_array()) {
    const ojson& jb = doc["buffers"];
    for (size_t i = 0; i < jb.size(); ++i) {
      const std::string ptr = "/buffers/" + std::to_string(i);
      const ojson& b = jb[i];
      uint64_t length = 0;
      if (!index_of(b, "byteLength", length)) throw Error(file + ptr + "/byteLength: must be a non-negative integer" + kRedo);
      std::string data;
      const bool has_uri = b.contains("uri") && b["uri"].is_string();
      if (has_uri) {
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
          const size_t comma = uri.find(',');
          if (comma == std::string::npos) throw Error(file + ptr + "/uri: a data: URI without a comma" + kRedo);
          const auto d = decode_base64(uri.substr(comma + 1), file + ptr + "/uri");
          data.assign(d.begin(), d.end());
        } else {
          data = read_uri(uri, file + ptr + "/uri");
        }
      } else if (i == 0 && glb && has_bin) {
        data = std::string(bin);
      } else if (!is_meshopt_fallback_buffer(b)) {
        throw Error(file + ptr + ": has no uri and is neither the GLB BIN chunk (only buffer 0 can be) nor an EXT_meshopt_compression " +
                    "fallback buffer; give it a uri, or mark it with extensions.EXT_meshopt_compression.fallback");
      }
      if (has_uri || !data.empty()) {
        if (data.size() < length)
          throw Error(file + ptr + "/byteLength: is " + std::to_string(length) + " but only " + std::to_string(data.size()) +
                      " bytes are there" + kRedo);
        data.resize(static_cast<size_t>(length));
      }
      buffers.push_back(std::move(data));
    }
  }
  decode_meshopt_buffers(doc, buffers, name, false);
  // One BIN chunk: every buffer 16-byte aligned in it, the views rebased.
  std::string merged;
  std::vector<size_t> base;
  for (const std::string& b : buffers) {
    merged.resize((merged.size() + 15) / 16 * 16, '\0');
    base.push_back(merged.size());
    merged += b;
  }
  if (doc.contains("bufferViews") && doc["bufferViews"].is_array())
    for (ojson& v : doc["bufferViews"]) {
      uint64_t b = 0, offset = 0;
      if (!index_of(v, "buffer", b) || b >= base.size()) continue;  // check_gltf_bytes refused these
      index_of(v, "byteOffset", offset);
      v["buffer"] = 0;
      v["byteOffset"] = offset + base[static_cast<size_t>(b)];
    }
  while (merged.size() % 4 != 0) merged.push_back('\0');
  if (!buffers.empty()) doc["buffers"] = ojson::array({ojson{{"byteLength", merged.size()}}});
  std::string text = doc.dump(-1, ' ', false, ojson::error_handler_t::replace);
  while (text.size() % 4 != 0) text.push_back(' ');
  const uint64_t total = 12 + 8 + text.size() + (buffers.empty() ? 0 : 8 + merged.size());
  if (total > 0xFFFFFFFFull)
    throw Error(file + "decoded, the meshopt-compressed asset would hold " + std::to_string(total) +
                " bytes, more than a GLB can; split the asset");
  std::string out;
  out.reserve(static_cast<size_t>(total));
  out += "glTF";
  put32(out, 2);
  put32(out, static_cast<uint32_t>(total));
  put32(out, static_cast<uint32_t>(text.size()));
  put32(out, 0x4E4F534Au);
  out += text;
  if (!buffers.empty()) {
    put32(out, static_cast<uint32_t>(merged.size()));
    put32(out, 0x004E4942u);
    out += merged;
  }
  return out;
}

}  // namespace tsk
