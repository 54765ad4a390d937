#include "io/accessor.h"

#include <algorithm>
#include <cstdio>

#include <torqueskin/types.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

namespace tsk {

namespace {

// The value of type T stored at p (glTF is little-endian, as is every host this builds for).
template <typename T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The reader also takes tinygltf's INT and DOUBLE, which glTF itself lacks.
size_t component_size(int ct) {
  if (ct == TINYGLTF_COMPONENT_TYPE_INT) return 4;
  if (ct == TINYGLTF_COMPONENT_TYPE_DOUBLE) return 8;
  return gltf_component_size(ct);
}

// Throws unless `count` elements of `nc` components from `byte_offset` lie inside bufferView
// `view_index` and the view inside its buffer; returns the stride. Called before anything is allocated.
size_t check_view_fits(const tinygltf::Model& model, int view_index, size_t byte_offset, size_t count, int nc, int ct,
                       size_t stride_override, const std::string& what) {
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
    throw Error(what + ": bufferView " + std::to_string(view_index) + " does not exist");
  const auto& view = model.bufferViews[view_index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    throw Error(what + ": bufferView " + std::to_string(view_index) + " names buffer " + std::to_string(view.buffer) +
                ", which does not exist");
  const auto& buffer = model.buffers[view.buffer].data;
  const size_t cs = component_size(ct);
  const size_t elem = cs * nc;
  const size_t stride = stride_override ? stride_override : (view.byteStride ? view.byteStride : elem);
  if (count == 0) return stride;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    throw Error(what + ": bufferView " + std::to_string(view_index) + " (byteOffset " + std::to_string(view.byteOffset) + ", byteLength " +
                std::to_string(view.byteLength) + ") runs past the end of buffer " + std::to_string(view.buffer) + " (" +
                std::to_string(buffer.size()) + " bytes); the file is truncated, export it again");
  // need = byte_offset + stride * (count - 1) + elem, refused before it could overflow.
  const bool fits = view.byteLength >= elem && view.byteLength - elem >= byte_offset &&
                    (count - 1) <= (view.byteLength - elem - byte_offset) / std::max<size_t>(stride, 1);
  if (!fits) {
    const long double need = static_cast<long double>(byte_offset) + static_cast<long double>(stride) * (count - 1) + elem;
    char need_text[48];
    std::snprintf(need_text, sizeof need_text, "%.0Lf", need);
    throw Error(what + ": accessor reads past the end of bufferView " + std::to_string(view_index) + " (it needs " + need_text +
                " bytes, the view has only " + std::to_string(view.byteLength) + "); the file is truncated or its accessor count is wrong");
  }
  return stride;
}

// Reads `count` elements of `nc` components from a bufferView into out (row-major).
void read_view(const tinygltf::Model& model, int view_index, size_t byte_offset, size_t count, int nc, int ct, bool normalized,
               size_t stride_override, const std::string& what, double* out) {
  const size_t stride = check_view_fits(model, view_index, byte_offset, count, nc, ct, stride_override, what);
  if (count == 0) return;
  const auto& view = model.bufferViews[view_index];
  const auto& buffer = model.buffers[view.buffer].data;
  const size_t cs = component_size(ct);
  const unsigned char* base = buffer.data() + view.byteOffset + byte_offset;
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < nc; ++c) out[i * nc + c] = read_component(base + i * stride + c * cs, ct, normalized);
}

}  // namespace

size_t gltf_component_size(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

const char* gltf_component_name(int ct) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    default: return nullptr;
  }
}

double read_component(const unsigned char* p, int ct, bool normalized) {
  switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const int8_t v = load<int8_t>(p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const int16_t v = load<int16_t>(p);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const uint16_t v = load<uint16_t>(p);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: return load<int32_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<uint32_t>(p);
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return load<double>(p);
  }
  return 0.0;
}

int accessor_components(const tinygltf::Model& model, int accessor) {
  if (accessor < 0 || accessor >= static_cast<int>(model.accessors.size())) return 0;  // callers report the shape they need
  return tinygltf::GetNumComponentsInType(static_cast<uint32_t>(model.accessors[accessor].type));
}

std::vector<double> read_accessor_as_double(const tinygltf::Model& model, int accessor, const std::string& what) {
  if (accessor < 0 || accessor >= static_cast<int>(model.accessors.size()))
    throw Error(what + ": accessor " + std::to_string(accessor) + " does not exist");
  const auto& acc = model.accessors[accessor];
  const int nc = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
  if (nc <= 0 || component_size(acc.componentType) == 0)
    throw Error(what + ": accessor " + std::to_string(accessor) + " has an invalid type or componentType");
  if (acc.bufferView >= 0) check_view_fits(model, acc.bufferView, acc.byteOffset, acc.count, nc, acc.componentType, 0, what);
  std::vector<double> out(acc.count * nc, 0.0);  // only once the bytes are known to be there
  if (acc.bufferView >= 0)
    read_view(model, acc.bufferView, acc.byteOffset, acc.count, nc, acc.componentType, acc.normalized, 0, what, out.data());
  if (acc.sparse.isSparse) {
    const size_t n = static_cast<size_t>(acc.sparse.count);
    std::vector<double> idx(n), vals(n * nc);
    read_view(model, acc.sparse.indices.bufferView, acc.sparse.indices.byteOffset, n, 1, acc.sparse.indices.componentType, false,
              component_size(acc.sparse.indices.componentType), what + " (sparse indices)", idx.data());
    read_view(model, acc.sparse.values.bufferView, acc.sparse.values.byteOffset, n, nc, acc.componentType, acc.normalized,
              component_size(acc.componentType) * nc, what + " (sparse values)", vals.data());
    for (size_t i = 0; i < n; ++i) {
      const size_t target = static_cast<size_t>(idx[i]);
      if (target >= acc.count)
        throw Error(what + ": sparse index " + std::to_string(target) + " is outside the accessor's count " + std::to_string(acc.count));
      for (int c = 0; c < nc; ++c) out[target * nc + c] = vals[i * nc + c];
    }
  }
  // glTF forbids NaN and infinity in accessors; one would spread through every result computed from it.
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw Error(what + ": " + (what.find("/attributes/") != std::string::npos ? "vertex " : "element ") + std::to_string(i / nc) +
                  " is not finite (" + (std::isnan(out[i]) ? "NaN" : "infinity") + " in accessor " + std::to_string(accessor) +
                  "; glTF allows finite numbers only); fix or re-export the file");
  return out;
}

std::vector<uint32_t> read_accessor_as_uint(const tinygltf::Model& model, int accessor, const std::string& what) {
  if (accessor < 0 || accessor >= static_cast<int>(model.accessors.size()))
    throw Error(what + ": accessor " + std::to_string(accessor) + " does not exist");
  const auto& acc = model.accessors[accessor];
  if (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || acc.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE || acc.normalized)
    throw Error(what + ": expected integer data, found a float or normalized accessor");
  const std::vector<double> d = read_accessor_as_double(model, accessor, what);
  std::vector<uint32_t> out(d.size());
  for (size_t i = 0; i < d.size(); ++i) {
    if (d[i] < 0)
      throw Error(what + ": negative index " + std::to_string(static_cast<long long>(d[i])) + " at element " + std::to_string(i));
    out[i] = static_cast<uint32_t>(d[i]);
  }
  return out;
}

}  // namespace tsk
