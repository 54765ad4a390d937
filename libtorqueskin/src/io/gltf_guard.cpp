#include "io/gltf_guard.h"

#include <torqueskin/load_policy.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tsk {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::atomic<bool> g_allow_external_uris{false};
}  // namespace

void set_allow_external_uris(bool allow) { g_allow_external_uris.store(allow); }
bool allow_external_uris() { return g_allow_external_uris.load(); }

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string not_regular(const std::string& path, mode_t mode) {
  return path + ": is " + std::string(kind_of(mode)) +
         ", not a regular file; only regular files are read (give the path of a file, not a FIFO, device or folder)";
}

}  // namespace

int json_nesting_depth(const char* text, size_t size, size_t& deepest_at) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  deepest_at = 0;
  for (size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        max_depth = depth;
        if (depth == kMaxGltfJsonDepth + 1) deepest_at = i;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return max_depth;
}

std::string read_regular_file(const std::string& path, const std::string& missing_message) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FileError(missing_message.empty() ? path + ": file not found" : missing_message);
  if (!S_ISREG(st.st_mode)) throw FileError(not_regular(path, st.st_mode));
  // O_NONBLOCK: should the path have been swapped for a FIFO since the stat, opening does not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw FileError(path + ": cannot open the file for reading");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw FileError(not_regular(path, st.st_mode));
  remember_input_file(path);  // no output of this process may replace it
  std::string bytes(static_cast<size_t>(st.st_size), '\0');
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, &bytes[got], bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path + ": cannot read the file (" + std::strerror(errno) + ")");
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  bytes.resize(got);  // a file that shrank while being read
  return bytes;
}

GuardSource disk_guard_source() {
  GuardSource s;
  s.on_disk = true;
  s.size_of = [](const std::string& path, uint64_t& size) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return false;
    if (!S_ISREG(st.st_mode)) throw Error(not_regular(path, st.st_mode));
    size = static_cast<uint64_t>(st.st_size);
    return true;
  };
  return s;
}

namespace {

std::string percent_decode(const std::string& s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2])));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

bool has_scheme(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (size_t i = 1; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ':') return true;
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return false;
  }
  return false;
}

// Whether `inner` is `outer` or below it (both normalised, absolute or both relative).
bool is_within(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *o != *i) return false;
  }
  return true;
}

constexpr const char* kAllowHint =
    "; keep resources next to the asset, or allow external URIs for trusted input (--allow-external-uris, tsk::set_allow_external_uris)";

}  // namespace

bool uri_is_non_relative(const std::string& uri) { return has_scheme(uri) || (!uri.empty() && (uri[0] == '/' || uri[0] == '\\')); }

std::string resolve_external_uri(const std::string& uri, const std::string& base_dir, const std::string& where, bool on_disk) {
  const std::string decoded = percent_decode(uri);
  const fs::path base = base_dir.empty() ? fs::path(".") : fs::path(base_dir);
  std::string joined = (base / decoded).generic_string();
  if (allow_external_uris()) return joined;
  const std::string quoted = "'" + uri + "'";
  if (has_scheme(decoded) || has_scheme(uri))
    throw Error(where + ": the URI " + quoted + " names a scheme; only relative paths and data: URIs are read" + kAllowHint);
  if (decoded.empty()) throw Error(where + ": the URI is empty; give a relative path or a data: URI");
  if (decoded[0] == '/' || decoded[0] == '\\' || fs::path(decoded).is_absolute() || fs::path(decoded).has_root_name())
    throw Error(where + ": the URI " + quoted + " is an absolute path; only paths relative to the asset's folder are read" + kAllowHint);
  if (decoded.find('\0') != std::string::npos) throw Error(where + ": the URI " + quoted + " holds a NUL byte");
  const fs::path rel = fs::path(decoded).lexically_normal();
  if (!rel.empty() && *rel.begin() == "..") throw Error(where + ": the URI " + quoted + " leads out of the asset's folder" + kAllowHint);
  if (on_disk) {
    std::error_code e1, e2;
    const fs::path cbase = fs::weakly_canonical(fs::absolute(base, e1), e1);
    const fs::path target = fs::weakly_canonical(fs::absolute(base / decoded, e2), e2);
    if (e1 || e2 || !is_within(cbase, target))
      throw Error(where + ": the URI " + quoted + " resolves (through a symbolic link) to " + target.generic_string() +
                  ", outside the asset's folder" + kAllowHint);
  }
  return joined;
}

namespace {

uint32_t get32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

using u128 = unsigned __int128;
constexpr uint64_t kHuge = uint64_t(1) << 62;  // "more than any file can hold"

std::string num(u128 v) {
  if (v > kHuge) return "more than 2^62";
  return std::to_string(static_cast<uint64_t>(v));
}

// A non-negative integer property, or nullopt-like false when absent or of another type (tinygltf
// reports those). Floats with an integral value count (1e8).
bool get_uint(const json& obj, const char* key, uint64_t& out) {
  if (!obj.is_object()) return false;
  auto it = obj.find(key);
  if (it == obj.end()) return false;
  if (it->is_number_unsigned()) {
    out = std::min<uint64_t>(it->get<uint64_t>(), kHuge);
    return true;
  }
  if (it->is_number_integer()) {
    const int64_t v = it->get<int64_t>();
    if (v < 0) return false;
    out = static_cast<uint64_t>(v);
    return true;
  }
  if (it->is_number_float()) {
    const double d = it->get<double>();
    if (!(d >= 0)) return false;
    out = d >= static_cast<double>(kHuge) ? kHuge : static_cast<uint64_t>(d);
    return true;
  }
  return false;
}

uint64_t component_size(uint64_t type) {
  switch (type) {
    case 5120:
    case 5121: return 1;
    case 5122:
    case 5123: return 2;
    case 5125:
    case 5126: return 4;
    default: return 0;
  }
}

uint64_t component_count(const json& acc) {
  auto it = acc.find("type");
  if (it == acc.end() || !it->is_string()) return 0;
  const std::string t = it->get<std::string>();
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4" || t == "MAT2") return 4;
  if (t == "MAT3") return 9;
  if (t == "MAT4") return 16;
  return 0;
}

// Bytes of base64 payload in a data URI, without decoding; false when it is not base64.
bool data_uri_size(const std::string& uri, uint64_t& size) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.compare(comma - std::min<size_t>(comma, 7), 7, ";base64") != 0) return false;
  uint64_t chars = 0;
  for (size_t i = comma + 1; i < uri.size(); ++i)
    if (uri[i] != '=' && uri[i] != '\n' && uri[i] != '\r') ++chars;
  size = chars * 6 / 8;
  return true;
}

const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

}  // namespace

namespace {

// Images are kept undecoded and never read (TINYGLTF_NO_EXTERNAL_IMAGE), but their URIs obey the
// same folder rule as buffers, so that no command passes on a reference lint refuses; on disk they
// are remembered as inputs too, so that a writer never replaces the rig's texture.
void check_image_uris(const json* images, const std::string& base_dir, const std::string& file, bool on_disk) {
  if (!images) return;
  for (size_t i = 0; i < images->size(); ++i) {
    const json* uri = member((*images)[i], "uri");
    if (!uri || !uri->is_string() || uri->get<std::string>().rfind("data:", 0) == 0) continue;
    const std::string path =
        resolve_external_uri(uri->get<std::string>(), base_dir, file + "/images/" + std::to_string(i) + "/uri", on_disk);
    if (on_disk) remember_input_file(path);
  }
}

}  // namespace

void check_gltf_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir, const GuardSource& source) {
  const char* json_begin = bytes.data();
  size_t json_size = bytes.size();
  bool glb = false, has_bin = false;
  uint64_t bin_size = 0;
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
    glb = true;
    if (bytes.size() < 20)
      throw Error(name + ": the GLB header is truncated (" + std::to_string(bytes.size()) +
                  " bytes; 20 needed); the file is damaged, export it again");
    const uint64_t total = get32(bytes, 8), json_len = get32(bytes, 12);
    if (total > bytes.size())
      throw Error(name + ": the GLB header says the file has " + std::to_string(total) + " bytes but it has " +
                  std::to_string(bytes.size()) + "; the file is truncated, export it again");
    if (20 + json_len > total)
      throw Error(name + ": the GLB JSON chunk claims " + std::to_string(json_len) + " bytes, past the end of the file (" +
                  std::to_string(total) + " bytes); the file is damaged, export it again");
    json_begin = bytes.data() + 20;
    json_size = static_cast<size_t>(json_len);
    uint64_t at = 20 + json_len;
    bool first_bin = true;
    while (at < total) {
      if (at + 8 > total)
        throw Error(name + ": the GLB ends inside a chunk header at byte " + std::to_string(at) + "; the file is damaged, export it again");
      const uint64_t len = get32(bytes, static_cast<size_t>(at)), type = get32(bytes, static_cast<size_t>(at) + 4);
      if (at + 8 + len > total)
        throw Error(name + ": the GLB chunk at byte " + std::to_string(at) + " claims " + std::to_string(len) +
                    " bytes, past the end of the file (" + std::to_string(total) + " bytes); the file is damaged, export it again");
      if (type == 0x004E4942u && first_bin) {
        has_bin = true;
        bin_size = len;
        first_bin = false;
      }
      at += 8 + len;
    }
  }
  size_t deepest_at = 0;
  const int depth = json_nesting_depth(json_begin, json_size, deepest_at);
  if (depth > kMaxGltfJsonDepth)
    throw Error(name + ": the JSON nests " + std::to_string(depth) + " levels deep (at most " + std::to_string(kMaxGltfJsonDepth) +
                "; level " + std::to_string(kMaxGltfJsonDepth + 1) + " opens at byte " +
                std::to_string(deepest_at + static_cast<size_t>(json_begin - bytes.data())) +
                "); no glTF needs that many, the file is damaged or hostile: export it again");
  const json doc = json::parse(json_begin, json_begin + json_size, nullptr, false);
  if (!doc.is_object()) return;  // tinygltf reports the syntax error

  auto array = [&](const char* key) -> const json* {
    const json* a = member(doc, key);
    return a && a->is_array() ? a : nullptr;
  };
  const std::string file = name + ": ";
  uint64_t asset_bytes = bytes.size();

  // Buffers against the bytes their sources have.
  std::vector<uint64_t> buffer_len;
  if (const json* buffers = array("buffers"))
    for (size_t i = 0; i < buffers->size(); ++i) {
      const json& b = (*buffers)[i];
      const std::string ptr = "/buffers/" + std::to_string(i);
      uint64_t len = 0;
      const bool has_len = get_uint(b, "byteLength", len);
      const json* uri = member(b, "uri");
      uint64_t have = 0;
      bool known = false;
      std::string what;
      if (uri && uri->is_string()) {
        const std::string u = uri->get<std::string>();
        if (u.rfind("data:", 0) == 0) {
          known = data_uri_size(u, have);
          what = "its data: URI";
        } else {
          const std::string path = resolve_external_uri(u, base_dir, file + ptr + "/uri", source.on_disk);
          if (source.size_of) {
            try {
              known = source.size_of(path, have);
            } catch (const Error& e) {
              throw Error(file + ptr + "/uri: " + e.what());
            }
          }
          what = "'" + u + "'";
          if (known) asset_bytes += have;
        }
      } else if (!uri && glb && i == 0 && has_bin) {
        known = true;
        have = bin_size;
        what = "the GLB BIN chunk";
      }
      if (has_len && known && len > have)
        throw Error(file + ptr + "/byteLength: is " + std::to_string(len) + " but " + what + " has only " + std::to_string(have) +
                    " bytes; the asset is truncated or its byteLength is wrong, export it again");
      buffer_len.push_back(has_len ? len : (known ? have : kHuge));
    }

  check_image_uris(array("images"), base_dir, file, source.on_disk);

  // Buffer views inside their buffers.
  std::vector<uint64_t> view_len, view_stride;
  if (const json* views = array("bufferViews"))
    for (size_t i = 0; i < views->size(); ++i) {
      const json& v = (*views)[i];
      const std::string ptr = "/bufferViews/" + std::to_string(i);
      uint64_t b = 0, off = 0, len = 0, stride = 0;
      get_uint(v, "byteOffset", off);
      get_uint(v, "byteStride", stride);
      const bool has_len = get_uint(v, "byteLength", len);
      if (get_uint(v, "buffer", b)) {
        if (b >= buffer_len.size())
          throw Error(file + ptr + "/buffer: names buffer " + std::to_string(b) + " but the asset has " +
                      std::to_string(buffer_len.size()) + "; the file is damaged, export it again");
        if (has_len && u128(off) + len > buffer_len[b])
          throw Error(file + ptr + ": byteOffset " + std::to_string(off) + " + byteLength " + std::to_string(len) + " runs past buffer " +
                      std::to_string(b) + " (" + num(buffer_len[b]) + " bytes); the file is damaged, export it again");
      }
      view_len.push_back(has_len ? len : 0);
      view_stride.push_back(stride);
    }

  auto view_index = [&](const json& obj, const std::string& ptr, uint64_t& view) {
    if (!get_uint(obj, "bufferView", view)) return false;
    if (view >= view_len.size())
      throw Error(file + ptr + "/bufferView: names bufferView " + std::to_string(view) + " but the asset has " +
                  std::to_string(view_len.size()) + "; the file is damaged, export it again");
    return true;
  };

  // Accessors inside their views, sparse parts too.
  if (const json* accessors = array("accessors"))
    for (size_t i = 0; i < accessors->size(); ++i) {
      const json& a = (*accessors)[i];
      const std::string ptr = "/accessors/" + std::to_string(i);
      uint64_t count = 0, ctype = 0, off = 0, view = 0;
      if (!get_uint(a, "count", count) || !get_uint(a, "componentType", ctype)) continue;
      const uint64_t elem = component_size(ctype) * component_count(a);
      if (elem == 0) continue;
      get_uint(a, "byteOffset", off);
      if (view_index(a, ptr, view)) {
        const uint64_t stride = view_stride[view] ? view_stride[view] : elem;
        const u128 need = count == 0 ? u128(0) : u128(off) + u128(count - 1) * stride + elem;
        if (need > view_len[view])
          throw Error(file + ptr + "/count: " + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes from byteOffset " +
                      std::to_string(off) + " need " + num(need) + " bytes but bufferView " + std::to_string(view) + " has " +
                      std::to_string(view_len[view]) + "; the file is damaged or hostile, export it again");
      } else {
        // No data: zeros (or decoded Draco data, or sparse). Bound what a reader would allocate.
        const u128 need = u128(count) * elem;
        const u128 cap = u128(asset_bytes) * 1024 + (uint64_t(64) << 20);
        if (need > cap)
          throw Error(file + ptr + "/count: " + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes (" + num(need) +
                      " bytes) without a bufferView, far more than a " + std::to_string(asset_bytes) +
                      "-byte asset can describe; the file is damaged or hostile, export it again");
      }
      const json* sparse = member(a, "sparse");
      if (!sparse || !sparse->is_object()) continue;
      uint64_t scount = 0;
      if (!get_uint(*sparse, "count", scount)) continue;
      if (scount > count)
        throw Error(file + ptr + "/sparse/count: " + std::to_string(scount) + " is more than the accessor's count " +
                    std::to_string(count) + "; the file is damaged, export it again");
      struct Part {
        const char* key;
        uint64_t elem;
      };
      const json* indices = member(*sparse, "indices");
      uint64_t itype = 0;
      const uint64_t isize = indices && get_uint(*indices, "componentType", itype) ? component_size(itype) : 0;
      for (const Part& part : {Part{"indices", isize}, Part{"values", elem}}) {
        const json* p = member(*sparse, part.key);
        if (!p || !p->is_object() || part.elem == 0) continue;
        const std::string pptr = ptr + "/sparse/" + part.key;
        uint64_t pview = 0, poff = 0;
        get_uint(*p, "byteOffset", poff);
        if (!view_index(*p, pptr, pview)) continue;
        const u128 need = u128(poff) + u128(scount) * part.elem;
        if (need > view_len[pview])
          throw Error(file + pptr + ": " + std::to_string(scount) + " entries of " + std::to_string(part.elem) + " bytes from byteOffset " +
                      std::to_string(poff) + " need " + num(need) + " bytes but bufferView " + std::to_string(pview) + " has " +
                      std::to_string(view_len[pview]) + "; the file is damaged, export it again");
      }
    }

  // KHR_draco_mesh_compression.bufferView in range (tinygltf reads it unchecked).
  if (const json* meshes = array("meshes"))
    for (size_t m = 0; m < meshes->size(); ++m) {
      const json* prims = member((*meshes)[m], "primitives");
      if (!prims || !prims->is_array()) continue;
      for (size_t p = 0; p < prims->size(); ++p) {
        const json* ext = member((*prims)[p], "extensions");
        const json* draco = ext ? member(*ext, "KHR_draco_mesh_compression") : nullptr;
        if (!draco || !draco->is_object()) continue;
        const std::string ptr =
            "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p) + "/extensions/KHR_draco_mesh_compression";
        const json* bv = member(*draco, "bufferView");
        if (!bv) continue;
        uint64_t view = 0;
        if (!bv->is_number_integer() || !get_uint(*draco, "bufferView", view))
          throw Error(file + ptr + "/bufferView: must be the index of a bufferView; the file is damaged, export it again");
        view_index(*draco, ptr, view);
      }
    }
}

}  // namespace tsk
