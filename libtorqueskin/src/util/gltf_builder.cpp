#include "util/gltf_builder.h"

#include <torqueskin/types.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <unistd.h>

namespace tsk {

int gltf_type_components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

int accessor_type_components(const std::string& type) {
  const int components = gltf_type_components(type);
  if (components == 0) throw Error("internal: unknown accessor type '" + type + "'");
  return components;
}

GltfBuilder::GltfBuilder(ojson& doc, std::vector<uint8_t>& bin, int buffer_index) : doc_(doc), bin_(bin), buffer_index_(buffer_index) {
  if (!doc_.contains("buffers")) doc_["buffers"] = ojson::array();
  while (static_cast<int>(doc_["buffers"].size()) <= buffer_index_) doc_["buffers"].push_back(ojson{{"byteLength", 0}});
  if (!doc_.contains("bufferViews")) doc_["bufferViews"] = ojson::array();
  if (!doc_.contains("accessors")) doc_["accessors"] = ojson::array();
}

int GltfBuilder::add_raw(const void* data, size_t bytes, size_t component_size, ComponentType ct, size_t count, const std::string& type,
                         int target, bool normalized, const ojson* min, const ojson* max) {
  // Align every view to 4 bytes (covers all component sizes and vertex-attribute rules).
  (void)component_size;
  while (bin_.size() % 4 != 0) bin_.push_back(0);
  const size_t offset = bin_.size();
  bin_.resize(offset + bytes);
  if (bytes) std::memcpy(bin_.data() + offset, data, bytes);
  ojson view = {{"buffer", buffer_index_}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (target) view["target"] = target;
  doc_["bufferViews"].push_back(view);
  ojson acc = {{"bufferView", doc_["bufferViews"].size() - 1}, {"componentType", static_cast<int>(ct)}, {"count", count}, {"type", type}};
  if (normalized) acc["normalized"] = true;
  if (min) acc["min"] = *min;
  if (max) acc["max"] = *max;
  doc_["accessors"].push_back(acc);
  return static_cast<int>(doc_["accessors"].size() - 1);
}

int GltfBuilder::add_floats(const std::vector<float>& values, const std::string& type, int target, bool with_min_max) {
  const int nc = accessor_type_components(type);
  if (values.size() % nc != 0) throw Error("internal: float accessor size is not a multiple of its type");
  const size_t count = values.size() / nc;
  // NaN or infinity is invalid glTF (and makes min/max null); no output may carry one.
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw Error("the " + type + " float array for accessor " + std::to_string(doc_.contains("accessors") ? doc_["accessors"].size() : 0) +
                  " holds " + (std::isnan(values[i]) ? "NaN" : "an infinite value") + " at element " + std::to_string(i / nc) +
                  " (glTF allows finite numbers only)");
  if (!with_min_max)
    return add_raw(values.data(), values.size() * 4, 4, ComponentType::Float, count, type, target, false, nullptr, nullptr);
  ojson mn = ojson::array(), mx = ojson::array();
  for (int c = 0; c < nc; ++c) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (size_t i = 0; i < count; ++i) {
      lo = std::min(lo, values[i * nc + c]);
      hi = std::max(hi, values[i * nc + c]);
    }
    if (count == 0) lo = hi = 0.f;
    mn.push_back(lo);
    mx.push_back(hi);
  }
  return add_raw(values.data(), values.size() * 4, 4, ComponentType::Float, count, type, target, false, &mn, &mx);
}

int GltfBuilder::add_uint32(const std::vector<uint32_t>& values, const std::string& type, int target) {
  const int nc = accessor_type_components(type);
  return add_raw(values.data(), values.size() * 4, 4, ComponentType::UInt32, values.size() / nc, type, target, false, nullptr, nullptr);
}

int GltfBuilder::add_uint16(const std::vector<uint16_t>& values, const std::string& type, int target) {
  const int nc = accessor_type_components(type);
  return add_raw(values.data(), values.size() * 2, 2, ComponentType::UInt16, values.size() / nc, type, target, false, nullptr, nullptr);
}

int GltfBuilder::add_uint8(const std::vector<uint8_t>& values, const std::string& type, int target, bool normalized) {
  const int nc = accessor_type_components(type);
  return add_raw(values.data(), values.size(), 1, ComponentType::UInt8, values.size() / nc, type, target, normalized, nullptr, nullptr);
}

void GltfBuilder::finish() {
  while (bin_.size() % 4 != 0) bin_.push_back(0);
  doc_["buffers"][buffer_index_]["byteLength"] = bin_.size();
}

void write_glb_atomic(const std::string& path, const ojson& doc, const std::vector<uint8_t>& bin) {
  std::string json = doc.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  std::string binpad(bin.begin(), bin.end());
  while (binpad.size() % 4 != 0) binpad.push_back('\0');
  const bool has_bin = !bin.empty();
  const uint32_t total = 12 + 8 + static_cast<uint32_t>(json.size()) + (has_bin ? 8 + static_cast<uint32_t>(binpad.size()) : 0);
  std::string out;
  out.reserve(total);
  auto put32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put32(0x46546C67u);  // "glTF"
  put32(2);
  put32(total);
  put32(static_cast<uint32_t>(json.size()));
  put32(0x4E4F534Au);  // "JSON"
  out += json;
  if (has_bin) {
    put32(static_cast<uint32_t>(binpad.size()));
    put32(0x004E4942u);  // "BIN\0"
    out += binpad;
  }
  write_file_atomic(path, out);
}

}  // namespace tsk
