#include "lint/glb_container.h"

#include <cstdio>
#include <cstring>

namespace tsk::lint {

namespace {

constexpr uint32_t kMagic = 0x46546C67u;  // "glTF"
constexpr uint32_t kJson = 0x4E4F534Au;   // "JSON"
constexpr uint32_t kBin = 0x004E4942u;    // "BIN\0"

uint32_t le32(const std::string& s, size_t at) {
  uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

std::string chunk_name(uint32_t type) {
  if (type == kJson) return "JSON";
  if (type == kBin) return "BIN";
  return hex32(type);
}

}  // namespace

Container read_container(const std::string& bytes, bool named_glb, Collector& out) {
  Container c;
  const bool magic = bytes.size() >= 4 && le32(bytes, 0) == kMagic;
  if (!magic) {
    if (named_glb) {
      if (bytes.size() < 4)
        out.add_at_offset("GLB_UNEXPECTED_END_OF_HEADER", static_cast<int64_t>(bytes.size()),
                          "Unexpected end of header: the file has " + std::to_string(bytes.size()) + " bytes.");
      else
        out.add_at_offset("GLB_INVALID_MAGIC", 0,
                          "Invalid GLB magic value (" + hex32(le32(bytes, 0)) + "); a .glb must start with \"glTF\".");
      return c;
    }
    c.json = std::string_view(bytes);
    c.ok = true;
    return c;
  }
  c.is_glb = true;
  if (bytes.size() < 12) {
    out.add_at_offset("GLB_UNEXPECTED_END_OF_HEADER", static_cast<int64_t>(bytes.size()),
                      "Unexpected end of header: the file has " + std::to_string(bytes.size()) + " bytes, a GLB header 12.");
    return c;
  }
  const uint32_t version = le32(bytes, 4);
  if (version != 2) {
    out.add_at_offset("GLB_INVALID_VERSION", 4, "Invalid GLB version value " + std::to_string(version) + ".");
    return c;
  }
  const uint32_t declared = le32(bytes, 8);
  size_t end = bytes.size();
  if (declared < 20) {
    out.add_at_offset("GLB_LENGTH_TOO_SMALL", 8, "Declared GLB length (" + std::to_string(declared) + ") is too small.");
  } else if (declared != bytes.size()) {
    out.add_at_offset(
        "GLB_LENGTH_MISMATCH", 8,
        "Declared length (" + std::to_string(declared) + ") does not match GLB length (" + std::to_string(bytes.size()) + ").");
    if (declared < end) end = declared;  // what follows the declared end is not part of the GLB
  }
  size_t at = 12;
  int index = 0;
  bool seen_json = false, seen_bin = false;
  while (at < end) {
    if (at + 8 > end) {
      out.add_at_offset("GLB_UNEXPECTED_END_OF_CHUNK_HEADER", static_cast<int64_t>(at), "Unexpected end of chunk header.");
      break;
    }
    const uint32_t len = le32(bytes, at), type = le32(bytes, at + 4);
    const size_t data = at + 8;
    if (len % 4 != 0)
      out.add_at_offset("GLB_CHUNK_LENGTH_UNALIGNED", static_cast<int64_t>(at),
                        "Length of " + chunk_name(type) + " chunk is not aligned to 4-byte boundaries.");
    if (data + static_cast<size_t>(len) > bytes.size()) {
      out.add_at_offset("GLB_UNEXPECTED_END_OF_CHUNK_DATA", static_cast<int64_t>(at),
                        "Unexpected end of chunk data: the " + chunk_name(type) + " chunk declares " + std::to_string(len) +
                            " bytes, the file has " + std::to_string(bytes.size() - data) + " after its header.");
      break;
    }
    if (data + static_cast<size_t>(len) > end) {
      out.add_at_offset("GLB_CHUNK_TOO_BIG", static_cast<int64_t>(at),
                        "Chunk (" + chunk_name(type) + ") length (" + std::to_string(len) + ") does not fit total GLB length.");
      break;
    }
    const std::string_view payload(bytes.data() + data, len);
    if (index == 0 && type != kJson)
      out.add_at_offset("GLB_UNEXPECTED_FIRST_CHUNK", static_cast<int64_t>(at),
                        "First chunk must be of JSON type. Found " + chunk_name(type) + " instead.");
    if (type == kJson) {
      if (seen_json) {
        out.add_at_offset("GLB_DUPLICATE_CHUNK", static_cast<int64_t>(at), "Chunk of type JSON has already been used.");
      } else {
        seen_json = true;
        if (len == 0) out.add_at_offset("GLB_EMPTY_CHUNK", static_cast<int64_t>(at), "Chunk (JSON) cannot have zero length.");
        c.json = payload;
        c.json_offset = static_cast<int64_t>(data);
        c.ok = len > 0;
      }
    } else if (type == kBin) {
      if (seen_bin) {
        out.add_at_offset("GLB_DUPLICATE_CHUNK", static_cast<int64_t>(at), "Chunk of type BIN has already been used.");
      } else {
        seen_bin = true;
        if (index != 1) out.add_at_offset("GLB_UNEXPECTED_BIN_CHUNK", static_cast<int64_t>(at), "BIN chunk must be the second chunk.");
        c.has_bin = true;
        c.bin = payload;
        c.bin_offset = static_cast<int64_t>(data);
      }
    } else {
      out.add_at_offset("GLB_UNKNOWN_CHUNK_TYPE", static_cast<int64_t>(at), "Unknown GLB chunk type: " + hex32(type) + ".");
    }
    at = data + len;
    ++index;
  }
  if (!seen_json && at >= end && index == 0)
    out.add_at_offset("GLB_UNEXPECTED_END_OF_CHUNK_HEADER", static_cast<int64_t>(at),
                      "Unexpected end of chunk header: the GLB has no JSON chunk.");
  return c;
}

}  // namespace tsk::lint
