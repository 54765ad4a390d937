#include "io/meshopt_decode.h"

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <vector>

namespace tsk {

namespace {

// Counts above this are refused before any product is formed (no glTF holds 2^40 elements).
constexpr uint64_t kMaxCount = uint64_t(1) << 40;

const std::string kExtPointer = std::string("/extensions/") + kMeshoptExtension;

template <class Json>
const Json* member(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

template <class Json>
const Json* extension_of(const Json& obj) {
  const Json* ext = member(obj, "extensions");
  return ext ? member(*ext, kMeshoptExtension) : nullptr;
}

bool fail(MeshoptProblem& problem, const std::string& pointer, const std::string& message) {
  problem.pointer = pointer;
  problem.message = message;
  return false;
}

// A non-negative integer property; `required` absent is a problem, optional absent leaves `out`.
template <class Json>
bool read_uint(const Json& obj, const char* key, bool required, uint64_t& out, MeshoptProblem& problem) {
  const Json* v = member(obj, key);
  const std::string ptr = kExtPointer + "/" + key;
  if (!v) return !required || fail(problem, ptr, std::string("the required property '") + key + "' is missing");
  if (v->is_number_unsigned()) {
    out = v->template get<uint64_t>();
    return true;
  }
  if (v->is_number_integer() && v->template get<int64_t>() >= 0) {
    out = static_cast<uint64_t>(v->template get<int64_t>());
    return true;
  }
  return fail(problem, ptr, std::string("'") + key + "' must be a non-negative integer");
}

template <class Json>
bool read_name(const Json& obj, const char* key, bool required, std::string& out, MeshoptProblem& problem) {
  const Json* v = member(obj, key);
  const std::string ptr = kExtPointer + "/" + key;
  if (!v) return !required || fail(problem, ptr, std::string("the required property '") + key + "' is missing");
  if (!v->is_string()) return fail(problem, ptr, std::string("'") + key + "' must be a string");
  out = v->template get<std::string>();
  return true;
}

}  // namespace

template <class Json>
bool has_meshopt_extension(const Json& view_json) {
  return extension_of(view_json) != nullptr;
}

template <class Json>
bool is_meshopt_fallback_buffer(const Json& buffer_json) {
  const Json* ext = extension_of(buffer_json);
  const Json* fallback = ext ? member(*ext, "fallback") : nullptr;
  return fallback && fallback->is_boolean() && fallback->template get<bool>();
}

template <class Json>
bool read_meshopt_view(const Json& view_json, uint64_t buffer_count, MeshoptView& out, MeshoptProblem& problem) {
  const Json* ext = extension_of(view_json);
  if (!ext || !ext->is_object()) return fail(problem, kExtPointer, "the extension must be an object");
  MeshoptView v;
  std::string mode = "ATTRIBUTES", filter = "NONE";
  if (!read_uint(*ext, "buffer", true, v.buffer, problem) || !read_uint(*ext, "byteOffset", false, v.byte_offset, problem) ||
      !read_uint(*ext, "byteLength", true, v.byte_length, problem) || !read_uint(*ext, "byteStride", true, v.byte_stride, problem) ||
      !read_uint(*ext, "count", true, v.count, problem) || !read_name(*ext, "mode", true, mode, problem) ||
      !read_name(*ext, "filter", false, filter, problem))
    return false;
  if (v.buffer >= buffer_count)
    return fail(problem, kExtPointer + "/buffer",
                "names buffer " + std::to_string(v.buffer) + " but the asset has " + std::to_string(buffer_count));
  if (mode == "ATTRIBUTES")
    v.mode = MeshoptMode::Attributes;
  else if (mode == "TRIANGLES")
    v.mode = MeshoptMode::Triangles;
  else if (mode == "INDICES")
    v.mode = MeshoptMode::Indices;
  else
    return fail(problem, kExtPointer + "/mode", "'" + mode + "' is not a mode (ATTRIBUTES, TRIANGLES or INDICES)");
  if (filter == "NONE")
    v.filter = MeshoptFilter::None;
  else if (filter == "OCTAHEDRAL")
    v.filter = MeshoptFilter::Octahedral;
  else if (filter == "QUATERNION")
    v.filter = MeshoptFilter::Quaternion;
  else if (filter == "EXPONENTIAL")
    v.filter = MeshoptFilter::Exponential;
  else
    return fail(problem, kExtPointer + "/filter", "'" + filter + "' is not a filter (NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL)");
  const std::string stride = kExtPointer + "/byteStride";
  const std::string s = std::to_string(v.byte_stride);
  if (v.byte_length == 0) return fail(problem, kExtPointer + "/byteLength", "must be at least 1");
  if (v.count == 0 || v.count > kMaxCount) return fail(problem, kExtPointer + "/count", "must be between 1 and 2^40");
  if (v.mode == MeshoptMode::Attributes) {
    if (v.byte_stride == 0 || v.byte_stride % 4 != 0 || v.byte_stride > 256)
      return fail(problem, stride, s + " is not allowed in mode ATTRIBUTES (a multiple of 4, at most 256)");
  } else {
    if (v.byte_stride != 2 && v.byte_stride != 4) return fail(problem, stride, s + " is not allowed in mode " + mode + " (2 or 4)");
    if (v.filter != MeshoptFilter::None) return fail(problem, kExtPointer + "/filter", "mode " + mode + " takes no filter");
    if (v.mode == MeshoptMode::Triangles && v.count % 3 != 0)
      return fail(problem, kExtPointer + "/count", std::to_string(v.count) + " is not a multiple of 3 (mode TRIANGLES)");
  }
  if (v.filter == MeshoptFilter::Octahedral && v.byte_stride != 4 && v.byte_stride != 8)
    return fail(problem, stride, s + " is not allowed with filter OCTAHEDRAL (4 or 8)");
  if (v.filter == MeshoptFilter::Quaternion && v.byte_stride != 8)
    return fail(problem, stride, s + " is not allowed with filter QUATERNION (8)");
  uint64_t parent_length = 0, parent_stride = 0;
  const Json* length = member(view_json, "byteLength");
  if (!length || !length->is_number_integer() || length->template get<int64_t>() < 0)
    return fail(problem, "/byteLength", "the bufferView needs a non-negative integer byteLength");
  parent_length = length->template get<uint64_t>();
  if (v.decoded_size() != parent_length)
    return fail(problem, "/byteLength",
                "is " + std::to_string(parent_length) + " but the compressed data decodes to count " + std::to_string(v.count) +
                    " x byteStride " + s + " = " + std::to_string(v.decoded_size()) + " bytes");
  if (const Json* ps = member(view_json, "byteStride")) {
    if (!ps->is_number_integer() || ps->template get<int64_t>() < 0) return fail(problem, "/byteStride", "must be a non-negative integer");
    parent_stride = ps->template get<uint64_t>();
    if (parent_stride != v.byte_stride)
      return fail(problem, "/byteStride", "is " + std::to_string(parent_stride) + " but the extension's byteStride is " + s);
  }
  if (v.decoded_size() / kMeshoptMaxExpansion > v.byte_length)
    return fail(problem, kExtPointer + "/byteLength",
                std::to_string(v.byte_length) + " compressed bytes cannot hold " + std::to_string(v.decoded_size()) +
                    " decoded bytes (at most " + std::to_string(kMeshoptMaxExpansion) + " times as many)");
  out = v;
  return true;
}

bool decode_meshopt_view(const MeshoptView& view, const unsigned char* compressed, unsigned char* out, MeshoptProblem& problem) {
  const size_t count = static_cast<size_t>(view.count), stride = static_cast<size_t>(view.byte_stride);
  const size_t size = static_cast<size_t>(view.byte_length);
  int rc = 0;
  const char* mode = "ATTRIBUTES";
  switch (view.mode) {
    case MeshoptMode::Attributes: rc = meshopt_decodeVertexBuffer(out, count, stride, compressed, size); break;
    case MeshoptMode::Triangles:
      mode = "TRIANGLES";
      rc = meshopt_decodeIndexBuffer(out, count, stride, compressed, size);
      break;
    case MeshoptMode::Indices:
      mode = "INDICES";
      rc = meshopt_decodeIndexSequence(out, count, stride, compressed, size);
      break;
  }
  if (rc != 0)
    return fail(problem, kExtPointer,
                std::string("the ") + mode + " bitstream does not decode (meshoptimizer error " + std::to_string(rc) +
                    ": damaged data, or a bitstream version other than 0)");
  switch (view.filter) {
    case MeshoptFilter::None: break;
    case MeshoptFilter::Octahedral: meshopt_decodeFilterOct(out, count, stride); break;
    case MeshoptFilter::Quaternion: meshopt_decodeFilterQuat(out, count, stride); break;
    case MeshoptFilter::Exponential: meshopt_decodeFilterExp(out, count, stride); break;
  }
  return true;
}

bool encode_meshopt_view(MeshoptMode mode, uint64_t count, uint64_t stride, const unsigned char* data, std::string& out) {
  out.clear();
  if (count == 0 || count > kMaxCount) return false;
  if (mode == MeshoptMode::Attributes ? (stride == 0 || stride % 4 != 0 || stride > 256) : (stride != 2 && stride != 4)) return false;
  if (mode == MeshoptMode::Triangles && count % 3 != 0) return false;
  const size_t n = static_cast<size_t>(count), size = static_cast<size_t>(stride);
  std::vector<unsigned char> encoded;
  if (mode == MeshoptMode::Attributes) {
    meshopt_encodeVertexVersion(0);
    encoded.resize(meshopt_encodeVertexBufferBound(n, size));
    encoded.resize(meshopt_encodeVertexBuffer(encoded.data(), encoded.size(), data, n, size));
  } else {
    std::vector<unsigned int> indices(n);
    size_t vertices = 1;
    for (size_t i = 0; i < n; ++i) {
      uint32_t v = 0;
      if (size == 2) {
        uint16_t h = 0;
        std::memcpy(&h, data + 2 * i, 2);
        v = h;
      } else {
        std::memcpy(&v, data + 4 * i, 4);
      }
      indices[i] = v;
      vertices = std::max<size_t>(vertices, static_cast<size_t>(v) + 1);
    }
    meshopt_encodeIndexVersion(1);
    if (mode == MeshoptMode::Triangles) {
      encoded.resize(meshopt_encodeIndexBufferBound(n, vertices));
      encoded.resize(meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), indices.data(), n));
    } else {
      encoded.resize(meshopt_encodeIndexSequenceBound(n, vertices));
      encoded.resize(meshopt_encodeIndexSequence(encoded.data(), encoded.size(), indices.data(), n));
    }
  }
  if (encoded.empty()) return false;
  MeshoptView view;
  view.mode = mode;
  view.count = count;
  view.byte_stride = stride;
  view.byte_length = encoded.size();
  std::vector<unsigned char> back(n * size);
  MeshoptProblem problem;
  if (!decode_meshopt_view(view, encoded.data(), back.data(), problem) || std::memcmp(back.data(), data, back.size()) != 0) return false;
  out.assign(reinterpret_cast<const char*>(encoded.data()), encoded.size());
  return true;
}

template bool read_meshopt_view(const nlohmann::json&, uint64_t, MeshoptView&, MeshoptProblem&);
template bool read_meshopt_view(const nlohmann::ordered_json&, uint64_t, MeshoptView&, MeshoptProblem&);
template bool has_meshopt_extension(const nlohmann::json&);
template bool has_meshopt_extension(const nlohmann::ordered_json&);
template bool is_meshopt_fallback_buffer(const nlohmann::json&);
template bool is_meshopt_fallback_buffer(const nlohmann::ordered_json&);

}  // namespace tsk
