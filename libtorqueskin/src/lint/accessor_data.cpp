#include "lint/accessor_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/accessor.h"
#include "io/meshopt_decode.h"
#include "lint/resource_uris.h"
#include "util/gltf_builder.h"

namespace tsk::lint {

namespace {

// Accessors without a bufferView are zeros of any count; reading more than this is refused so a
// forged count cannot exhaust memory.
constexpr uint64_t kMaxViewlessValues = uint64_t(1) << 26;

// Strict RFC 4648 base64 (padding optional); false on any other character.
bool decode_base64(std::string_view text, std::string& out) {
  out.clear();
  out.reserve(text.size() / 4 * 3 + 3);
  uint32_t acc = 0;
  int bits = 0;
  size_t pad = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else if (c == '=') {
      ++pad;
      continue;
    } else
      return false;
    if (pad) return false;  // data after padding
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return pad <= 2;
}

}  // namespace

GltfData::GltfData(const json& doc, const Container& c, const std::string& base_dir, bool allow_external, Collector& report)
    : report_(report), props_(report) {
  load_buffers(doc, c, base_dir, allow_external);
  load_views(doc);
  load_accessors(doc);
  check_floats();
}

std::string_view GltfData::view_data(int64_t view) const {
  if (view < 0 || static_cast<uint64_t>(view) >= views_.size() || !views_[static_cast<size_t>(view)].ok) return {};
  return views_[static_cast<size_t>(view)].data;
}

const AccessorDesc* GltfData::accessor(int64_t index) const {
  if (index < 0 || static_cast<uint64_t>(index) >= accessors_.size()) return nullptr;
  return &accessors_[static_cast<size_t>(index)];
}

void GltfData::load_buffers(const json& doc, const Container& c, const std::string& base_dir, bool allow_external) {
  const json* buffers = props_.array(doc, "", "buffers", false);
  if (!buffers) return;
  buffers_.resize(buffers->size());
  for (size_t i = 0; i < buffers->size(); ++i) {
    const std::string ptr = pointer_join("/buffers", i);
    const json& b = (*buffers)[i];
    Buffer& buf = buffers_[i];
    if (!b.is_object()) {
      props_.mismatch(b, ptr, "object");
      continue;
    }
    int64_t len = 0;
    if (!props_.integer(b, ptr, "byteLength", true, len, 1)) continue;
    buf.byte_length = static_cast<uint64_t>(len);
    std::string uri;
    const bool has_uri = props_.string(b, ptr, "uri", false, uri);
    if (!has_uri && b.contains("uri")) continue;  // mistyped: reported
    std::string_view data;
    if (!has_uri && (i != 0 || !c.is_glb) && is_meshopt_fallback_buffer(b)) {
      buf.fallback = true;  // no bytes of its own: its views are decoded (load_views), as the validator allows
      continue;
    }
    if (!has_uri) {
      if (i != 0 || !c.is_glb) {
        report_.add(i == 0 ? "BUFFER_MISSING_GLB_DATA" : "BUFFER_NON_FIRST_GLB", ptr,
                    i == 0 ? "Buffer refers to an unresolved GLB binary chunk (this is not a GLB)."
                           : "Buffer referring to GLB binary chunk must be the first.");
        continue;
      }
      if (!c.has_bin) {
        report_.add("BUFFER_MISSING_GLB_DATA", ptr, "Buffer refers to an unresolved GLB binary chunk: the GLB has no BIN chunk.");
        continue;
      }
      data = c.bin;
      if (data.size() < buf.byte_length)
        report_.add("BUFFER_EXTERNAL_BYTELENGTH_MISMATCH", ptr,
                    "Actual data length " + std::to_string(data.size()) + " is less than the declared buffer byteLength " +
                        std::to_string(buf.byte_length) + ".");
      else if (data.size() > buf.byte_length + 3)
        report_.add("BUFFER_GLB_CHUNK_TOO_BIG", ptr,
                    "GLB-stored BIN chunk contains " + std::to_string(data.size() - buf.byte_length) + " extra padding byte(s).");
    } else if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      const std::string header = comma == std::string::npos ? std::string() : uri.substr(5, comma - 5);
      const size_t semi = header.find(';');
      const std::string mime = header.substr(0, semi);
      if (comma == std::string::npos || semi == std::string::npos || header.substr(semi) != ";base64") {
        report_.add("INVALID_URI", pointer_join(ptr, "uri"), "Invalid URI: a buffer data URI must be data:<mime>;base64,<data>.");
        continue;
      }
      if (mime != "application/octet-stream" && mime != "application/gltf-buffer")
        report_.add(
            "BUFFER_DATA_URI_MIME_TYPE_INVALID", pointer_join(ptr, "uri"),
            "Buffer's Data URI MIME-Type must be 'application/octet-stream' or 'application/gltf-buffer'. Found '" + mime + "' instead.");
      auto owned = std::make_unique<std::string>();
      if (!decode_base64(std::string_view(uri).substr(comma + 1), *owned)) {
        report_.add("INVALID_URI", pointer_join(ptr, "uri"), "Invalid URI: the data URI's base64 payload has invalid characters.");
        continue;
      }
      data = *owned;
      owned_.push_back(std::move(owned));
      if (data.size() != buf.byte_length)
        report_.add("BUFFER_EMBEDDED_BYTELENGTH_MISMATCH", ptr,
                    "Actual data length " + std::to_string(data.size()) + " is not equal to the declared buffer byteLength " +
                        std::to_string(buf.byte_length) + ".");
    } else {
      const std::string where = pointer_join(ptr, "uri");
      const std::string resolved = resolve_resource_uri(uri, where, base_dir, allow_external, report_);
      if (resolved.empty()) continue;
      if (!allow_external) {
        report_.add("FILE_NOT_FOUND", where, "File not found. " + uri + " (external files are not read in this mode).");
        continue;
      }
      namespace fs = std::filesystem;
      const fs::path path(resolved);
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        report_.add("FILE_NOT_FOUND", pointer_join(ptr, "uri"), "File not found. " + path.string());
        continue;
      }
      const uint64_t size = fs::file_size(path, ec);
      auto owned = std::make_unique<std::string>();
      std::ifstream in(path, std::ios::binary);
      const uint64_t want = std::min<uint64_t>(ec ? 0 : size, buf.byte_length);
      owned->resize(static_cast<size_t>(want));
      if (!in || !in.read(owned->data(), static_cast<std::streamsize>(want))) {
        report_.add("FILE_NOT_FOUND", pointer_join(ptr, "uri"), "File cannot be read: " + path.string());
        continue;
      }
      data = *owned;
      owned_.push_back(std::move(owned));
      if (size < buf.byte_length)
        report_.add("BUFFER_EXTERNAL_BYTELENGTH_MISMATCH", ptr,
                    "Actual data length " + std::to_string(size) + " is less than the declared buffer byteLength " +
                        std::to_string(buf.byte_length) + ".");
    }
    buf.loaded = true;
    buf.data = data.substr(0, static_cast<size_t>(std::min<uint64_t>(data.size(), buf.byte_length)));
    buffer_bytes_ += buf.data.size();
  }
}

void GltfData::load_views(const json& doc) {
  const json* views = props_.array(doc, "", "bufferViews", false);
  if (!views) return;
  views_.resize(views->size());
  for (size_t i = 0; i < views->size(); ++i) {
    const std::string ptr = pointer_join("/bufferViews", i);
    const json& v = (*views)[i];
    View& view = views_[i];
    if (!v.is_object()) {
      props_.mismatch(v, ptr, "object");
      continue;
    }
    int64_t buffer = -1, offset = 0, length = 0, stride = 0;
    const bool ok_buffer = props_.index(v, ptr, "buffer", true, buffers_.size(), buffer);
    const bool ok_offset = !v.contains("byteOffset") || props_.integer(v, ptr, "byteOffset", false, offset, 0);
    const bool ok_length = props_.integer(v, ptr, "byteLength", true, length, 1);
    bool ok_stride = true;
    if (v.contains("byteStride")) {
      ok_stride = props_.integer(v, ptr, "byteStride", false, stride, 4, 252);
      if (ok_stride && stride % 4 != 0) {
        report_.add("VALUE_NOT_IN_RANGE", pointer_join(ptr, "byteStride"),
                    "Value " + std::to_string(stride) + " is out of range: byteStride must be a multiple of 4.");
        ok_stride = false;
      }
    }
    if (!ok_buffer || !ok_offset || !ok_length || !ok_stride) continue;
    const Buffer& buf = buffers_[static_cast<size_t>(buffer)];
    view.offset = static_cast<uint64_t>(offset);
    view.length = static_cast<uint64_t>(length);
    view.stride = static_cast<uint64_t>(stride);
    view.has_stride = v.contains("byteStride");
    view.has_target = v.contains("target");
    if (buf.byte_length && (view.offset > buf.byte_length || view.length > buf.byte_length - view.offset)) {
      report_.add("BUFFER_VIEW_TOO_LONG", ptr,
                  "BufferView does not fit buffer (" + std::to_string(buffer) + ") byteLength (" + std::to_string(buf.byte_length) + ").");
      continue;
    }
    if (has_meshopt_extension(v)) {
      decode_meshopt(v, ptr, view);
      continue;
    }
    if (buf.fallback) {
      report_.add("TSK_MESHOPT_INVALID", pointer_join(ptr, "buffer"),
                  "The bufferView is not compressed but its buffer " + std::to_string(buffer) +
                      " is an EXT_meshopt_compression fallback buffer without data.");
      continue;
    }
    view.ok = buf.loaded;
    if (buf.loaded && view.offset + view.length <= buf.data.size())
      view.data = buf.data.substr(static_cast<size_t>(view.offset), static_cast<size_t>(view.length));
    else
      view.ok = false;  // the buffer's data is short: reported on the buffer
  }
}

void GltfData::decode_meshopt(const json& v, const std::string& ptr, View& view) {
  MeshoptView mv;
  MeshoptProblem problem;
  if (!read_meshopt_view(v, buffers_.size(), mv, problem)) {
    report_.add("TSK_MESHOPT_INVALID", ptr + problem.pointer, problem.message + ".");
    return;
  }
  const std::string ext = pointer_join(pointer_join(ptr, "extensions"), kMeshoptExtension);
  const Buffer& source = buffers_[static_cast<size_t>(mv.buffer)];
  if (source.fallback) {
    report_.add("TSK_MESHOPT_INVALID", pointer_join(ext, "buffer"),
                "Compressed data comes from buffer " + std::to_string(mv.buffer) + ", a fallback buffer.");
    return;
  }
  if (!source.loaded) return;  // reported on the buffer
  if (mv.byte_offset > source.data.size() || mv.byte_length > source.data.size() - mv.byte_offset) {
    report_.add("TSK_MESHOPT_INVALID", pointer_join(ext, "byteLength"),
                "The compressed bytes (byteOffset " + std::to_string(mv.byte_offset) + ", byteLength " + std::to_string(mv.byte_length) +
                    ") do not fit buffer " + std::to_string(mv.buffer) + " (" + std::to_string(source.data.size()) + " bytes).");
    return;
  }
  // Overlapping views could each expand the same bytes: bound the sum as the loader does.
  meshopt_decoded_ += mv.decoded_size();
  if (meshopt_decoded_ > kMeshoptMaxExpansion * std::max<uint64_t>(buffer_bytes_, 1)) {
    report_.add("TSK_MESHOPT_INVALID", pointer_join(ext, "count"),
                "The compressed views decode to more than " + std::to_string(kMeshoptMaxExpansion) + " times the asset's " +
                    std::to_string(buffer_bytes_) + " bytes of buffers; no valid meshopt data expands that much.");
    return;
  }
  auto owned = std::make_unique<std::string>(static_cast<size_t>(mv.decoded_size()), '\0');
  if (!decode_meshopt_view(mv, reinterpret_cast<const unsigned char*>(source.data.data()) + mv.byte_offset,
                           reinterpret_cast<unsigned char*>(owned->data()), problem)) {
    report_.add("TSK_MESHOPT_INVALID", ptr + problem.pointer, problem.message + ".");
    return;
  }
  view.data = *owned;
  view.ok = true;
  owned_.push_back(std::move(owned));
}

void GltfData::load_accessors(const json& doc) {
  const json* accessors = props_.array(doc, "", "accessors", false);
  if (!accessors) return;
  accessors_.resize(accessors->size());
  for (size_t i = 0; i < accessors->size(); ++i) {
    const std::string ptr = pointer_join("/accessors", i);
    const json& j = (*accessors)[i];
    if (!j.is_object()) {
      props_.mismatch(j, ptr, "object");
      continue;
    }
    load_accessor(j, ptr, accessors_[i]);
  }
}

void GltfData::load_accessor(const json& j, const std::string& ptr, AccessorDesc& a) {
  int64_t view = -1, offset = 0;
  if (!read_accessor_fields(j, ptr, a, view, offset)) return;
  const size_t elem = element_layout(a);
  if (!place_accessor(ptr, a, view, offset, elem)) return;
  if (!load_sparse(j, ptr, a, elem)) return;
  a.usable = true;
}

bool GltfData::read_accessor_fields(const json& j, const std::string& ptr, AccessorDesc& a, int64_t& view, int64_t& offset) {
  int64_t ct = 0, count = 0;
  const bool ok_view = !j.contains("bufferView") || props_.index(j, ptr, "bufferView", false, views_.size(), view);
  const bool ok_offset = !j.contains("byteOffset") || props_.integer(j, ptr, "byteOffset", false, offset, 0);
  bool ok_ct = props_.integer(j, ptr, "componentType", true, ct, std::numeric_limits<int64_t>::min());
  if (ok_ct && gltf_component_size(static_cast<int>(ct)) == 0) {
    report_.add("VALUE_NOT_IN_LIST", pointer_join(ptr, "componentType"),
                "Invalid value '" + std::to_string(ct) + "'. Valid values are (5120, 5121, 5122, 5123, 5125, 5126).");
    ok_ct = false;
  }
  const bool ok_count = props_.integer(j, ptr, "count", true, count, 1);
  std::string type;
  bool ok_type = props_.string(j, ptr, "type", true, type);
  if (ok_type && gltf_type_components(type) == 0) {
    report_.add("VALUE_NOT_IN_LIST", pointer_join(ptr, "type"),
                "Invalid value '" + type + "'. Valid values are ('SCALAR', 'VEC2', 'VEC3', 'VEC4', 'MAT2', 'MAT3', 'MAT4').");
    ok_type = false;
  }
  bool normalized = false;
  if (j.contains("normalized") && !props_.boolean(j, ptr, "normalized", false, normalized)) return false;
  if (!ok_view || !ok_offset || !ok_ct || !ok_count || !ok_type) return false;
  a.component_type = static_cast<int>(ct);
  a.components = gltf_type_components(type);
  a.type = type;
  a.count = static_cast<uint64_t>(count);
  a.normalized = normalized;
  a.component_size = gltf_component_size(a.component_type);
  if (normalized && (ct == kFloat || ct == kUnsignedInt)) {
    report_.add("ACCESSOR_NORMALIZED_INVALID", pointer_join(ptr, "normalized"), "Only (u)byte and (u)short accessors can be normalized.");
    return false;
  }
  return true;
}

size_t GltfData::element_layout(AccessorDesc& a) {
  const std::string& type = a.type;
  // Matrix columns start on 4-byte boundaries (MAT2/MAT3 of bytes, MAT3 of shorts are padded).
  a.rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : a.components;
  const int columns = a.components / a.rows;
  a.column_stride = (a.rows * a.component_size + 3) / 4 * 4;
  if (columns == 1) a.column_stride = a.rows * a.component_size;
  const size_t elem = a.column_stride * static_cast<size_t>(columns);
  return elem;
}

bool GltfData::place_accessor(const std::string& ptr, AccessorDesc& a, int64_t view, int64_t offset, size_t elem) {
  if (view >= 0) {
    a.has_view = true;
    const View& v = views_[static_cast<size_t>(view)];
    a.view_has_stride = v.has_stride;
    a.view_has_target = v.has_target;
    if (static_cast<uint64_t>(offset) % a.component_size != 0)
      report_.add(
          "ACCESSOR_OFFSET_ALIGNMENT", pointer_join(ptr, "byteOffset"),
          "Offset " + std::to_string(offset) + " is not a multiple of componentType length " + std::to_string(a.component_size) + ".");
    else if ((v.offset + static_cast<uint64_t>(offset)) % a.component_size != 0)
      report_.add("ACCESSOR_TOTAL_OFFSET_ALIGNMENT", ptr,
                  "Accessor's total byteOffset " + std::to_string(v.offset + offset) + " isn't a multiple of componentType length " +
                      std::to_string(a.component_size) + ".");
    a.stride = v.stride ? v.stride : elem;
    if (v.stride && v.stride < elem) {
      report_.add("ACCESSOR_SMALL_BYTESTRIDE", ptr,
                  "Referenced bufferView's byteStride value " + std::to_string(v.stride) + " is less than accessor element's length " +
                      std::to_string(elem) + ".");
      return false;
    }
    // offset + stride·(count − 1) + elem ≤ length, in a form that cannot overflow.
    const uint64_t off = static_cast<uint64_t>(offset);
    const bool fits = off <= v.length && elem <= v.length - off && a.count - 1 <= (v.length - off - elem) / a.stride;
    if (!fits) {
      const long double need = static_cast<long double>(a.stride) * static_cast<long double>(a.count - 1) + static_cast<long double>(elem);
      char length[32];
      std::snprintf(length, sizeof length, "%.0Lf", need);
      report_.add("ACCESSOR_TOO_LONG", ptr,
                  "Accessor (offset: " + std::to_string(offset) + ", length: " + length + ") does not fit referenced bufferView [" +
                      std::to_string(view) + "] length " + std::to_string(v.length) + ".");
      return false;
    }
    if (!v.ok) return false;  // its buffer is missing or short: reported there
    a.bytes = v.data.substr(static_cast<size_t>(offset));
  } else if (a.count > kMaxViewlessValues || a.count * static_cast<uint64_t>(a.components) > kMaxViewlessValues) {
    report_.add("VALUE_NOT_IN_RANGE", pointer_join(ptr, "count"),
                "Value " + std::to_string(a.count) + " is out of range for an accessor without bufferView (at most " +
                    std::to_string(kMaxViewlessValues) + " values are read).");
    return false;
  }
  return true;
}

bool GltfData::load_sparse(const json& j, const std::string& ptr, AccessorDesc& a, size_t elem) {
  if (const json* sparse = props_.object(j, ptr, "sparse", false)) {
    const std::string sp = pointer_join(ptr, "sparse");
    int64_t sc = 0;
    if (!props_.integer(*sparse, sp, "count", true, sc, 1)) return false;
    if (static_cast<uint64_t>(sc) > a.count) {
      report_.add("ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", pointer_join(sp, "count"),
                  "Sparse accessor overrides more elements (" + std::to_string(sc) + ") than the base accessor contains (" +
                      std::to_string(a.count) + ").");
      return false;
    }
    const json* idx = props_.object(*sparse, sp, "indices", true);
    const json* val = props_.object(*sparse, sp, "values", true);
    if (!idx || !val) return false;
    const std::string ip = pointer_join(sp, "indices"), vp = pointer_join(sp, "values");
    int64_t iview = -1, ioff = 0, ict = 0, vview = -1, voff = 0;
    const bool ok = props_.index(*idx, ip, "bufferView", true, views_.size(), iview) &&
                    (!idx->contains("byteOffset") || props_.integer(*idx, ip, "byteOffset", false, ioff, 0)) &&
                    props_.integer(*idx, ip, "componentType", true, ict, std::numeric_limits<int64_t>::min());
    const bool okv = props_.index(*val, vp, "bufferView", true, views_.size(), vview) &&
                     (!val->contains("byteOffset") || props_.integer(*val, vp, "byteOffset", false, voff, 0));
    if (!ok || !okv) return false;
    if (ict != kUnsignedByte && ict != kUnsignedShort && ict != kUnsignedInt) {
      report_.add("VALUE_NOT_IN_LIST", pointer_join(ip, "componentType"),
                  "Invalid value '" + std::to_string(ict) + "'. Valid values are (5121, 5123, 5125).");
      return false;
    }
    const View& iv = views_[static_cast<size_t>(iview)];
    const View& vv = views_[static_cast<size_t>(vview)];
    const uint64_t isz = gltf_component_size(static_cast<int>(ict));
    const uint64_t n = static_cast<uint64_t>(sc);
    if (static_cast<uint64_t>(ioff) > iv.length || n > (iv.length - ioff) / isz) {
      report_.add("ACCESSOR_TOO_LONG", ip,
                  "Sparse indices (offset: " + std::to_string(ioff) + ", length: " + std::to_string(n * isz) +
                      ") do not fit referenced bufferView [" + std::to_string(iview) + "] length " + std::to_string(iv.length) + ".");
      return false;
    }
    if (static_cast<uint64_t>(voff) > vv.length || n > (vv.length - voff) / elem) {
      report_.add("ACCESSOR_TOO_LONG", vp,
                  "Sparse values (offset: " + std::to_string(voff) + ", length: " + std::to_string(n * elem) +
                      ") do not fit referenced bufferView [" + std::to_string(vview) + "] length " + std::to_string(vv.length) + ".");
      return false;
    }
    if (!iv.ok || !vv.ok) return false;
    a.sparse = true;
    a.sparse_count = n;
    a.sparse_index_type = static_cast<int>(ict);
    a.sparse_indices = iv.data.substr(static_cast<size_t>(ioff), static_cast<size_t>(n * isz));
    a.sparse_values = vv.data.substr(static_cast<size_t>(voff), static_cast<size_t>(n * elem));
    bool in_range = true;
    for (uint64_t k = 0; k < n && in_range; ++k) {
      uint32_t target = 0;
      std::memcpy(&target, a.sparse_indices.data() + k * isz, isz);  // little-endian hosts
      if (target >= a.count) {
        report_.add("ACCESSOR_SPARSE_INDEX_OOB", ip,
                    "Accessor sparse indices element at index " + std::to_string(k) +
                        " is greater than or equal to the number of accessor elements: " + std::to_string(target) +
                        " >= " + std::to_string(a.count) + ".");
        in_range = false;
      }
    }
    if (!in_range) return false;
  } else if (j.contains("sparse")) {
    return false;  // mistyped: reported
  }
  return true;
}

bool GltfData::read_doubles(int64_t index, std::vector<double>& out) const {
  const AccessorDesc* a = accessor(index);
  if (!a || !a->usable) return false;
  const size_t nc = static_cast<size_t>(a->components);
  out.assign(static_cast<size_t>(a->count) * nc, 0.0);
  // Offset of component c inside an element (matrix columns padded).
  auto at = [&](size_t c) { return (c / a->rows) * a->column_stride + (c % a->rows) * a->component_size; };
  if (a->has_view) {
    const auto* base = reinterpret_cast<const unsigned char*>(a->bytes.data());
    for (size_t i = 0; i < a->count; ++i)
      for (size_t c = 0; c < nc; ++c) out[i * nc + c] = read_component(base + i * a->stride + at(c), a->component_type, a->normalized);
  }
  if (a->sparse) {
    const size_t isz = gltf_component_size(a->sparse_index_type);
    const size_t elem = (nc / a->rows) * a->column_stride;
    const auto* vals = reinterpret_cast<const unsigned char*>(a->sparse_values.data());
    for (size_t k = 0; k < a->sparse_count; ++k) {
      uint32_t target = 0;
      std::memcpy(&target, a->sparse_indices.data() + k * isz, isz);
      for (size_t c = 0; c < nc; ++c) out[target * nc + c] = read_component(vals + k * elem + at(c), a->component_type, a->normalized);
    }
  }
  return true;
}

bool GltfData::read_uints(int64_t index, std::vector<uint32_t>& out) const {
  const AccessorDesc* a = accessor(index);
  if (!a || !a->usable || a->normalized) return false;
  if (a->component_type != kUnsignedByte && a->component_type != kUnsignedShort && a->component_type != kUnsignedInt) return false;
  std::vector<double> d;
  if (!read_doubles(index, d)) return false;
  out.resize(d.size());
  for (size_t i = 0; i < d.size(); ++i) out[i] = static_cast<uint32_t>(d[i]);
  return true;
}

void GltfData::check_floats() {
  std::vector<double> values;
  for (size_t i = 0; i < accessors_.size(); ++i) {
    const AccessorDesc& a = accessors_[i];
    if (!a.usable || a.component_type != kFloat) continue;
    read_doubles(static_cast<int64_t>(i), values);
    size_t bad = 0, first = 0;
    for (size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]) && bad++ == 0) first = k;
    if (bad)
      report_.add("ACCESSOR_INVALID_FLOAT", pointer_join("/accessors", i),
                  "Accessor element at index " + std::to_string(first) + " is NaN or Infinity" +
                      (bad > 1 ? " (" + std::to_string(bad) + " such values)." : "."));
  }
}

}  // namespace tsk::lint
