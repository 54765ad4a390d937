// Appends binary data to a glTF document as bufferViews + accessors (ECOSYSTEM.md: reference binary
// data by accessor, offsets aligned to the component size, no byteStride/target on non-vertex views).
// Used by the extension writer and the sample generator; the JSON is nlohmann::ordered_json so key
// order, and therefore the output bytes, are deterministic.
#pragma once
#include <nlohmann/json.hpp>

#include "io/output_file.h"  // write_file_atomic, which the writers of glTF files call

#include <cstdint>
#include <string>
#include <vector>

namespace tsk {

using ojson = nlohmann::ordered_json;

// glTF componentType codes.
enum class ComponentType : int { Int8 = 5120, UInt8 = 5121, Int16 = 5122, UInt16 = 5123, UInt32 = 5125, Float = 5126 };

class GltfBuilder {
 public:
  // `doc` is the glTF JSON being extended; `bin` the bytes of buffer `buffer_index` (created on
  // first use if the document has no such buffer). New data is appended after the existing bytes.
  GltfBuilder(ojson& doc, std::vector<uint8_t>& bin, int buffer_index = 0);

  // Each returns the index of the new accessor. `type` is "SCALAR", "VEC3", "MAT3", ...
  // `target` 0 means none (non-vertex data); 34962 ARRAY_BUFFER, 34963 ELEMENT_ARRAY_BUFFER.
  // with_min_max writes accessor.min/max (required by glTF for POSITION).
  int add_floats(const std::vector<float>& values, const std::string& type, int target = 0, bool with_min_max = false);
  int add_uint32(const std::vector<uint32_t>& values, const std::string& type, int target = 0);
  int add_uint16(const std::vector<uint16_t>& values, const std::string& type, int target = 0);
  int add_uint8(const std::vector<uint8_t>& values, const std::string& type, int target = 0, bool normalized = false);

  // Writes buffers[buffer_index].byteLength; call once after the last add.
  void finish();

 private:
  int add_raw(const void* data, size_t bytes, size_t component_size, ComponentType ct, size_t count, const std::string& type, int target,
              bool normalized, const ojson* min, const ojson* max);
  ojson& doc_;
  std::vector<uint8_t>& bin_;
  int buffer_index_;
};

// Number of components of an accessor type ("VEC3" -> 3, "MAT4" -> 16); 0 for an unknown type (lint).
int gltf_type_components(const std::string& type);
// The same, throwing on an unknown type (the writer's own types are always known).
int accessor_type_components(const std::string& type);

// Writes a GLB container (JSON chunk padded with spaces, BIN chunk padded with zeros) atomically:
// to a temporary file beside `path`, then renamed over it. Throws tsk::Error naming the path.
void write_glb_atomic(const std::string& path, const ojson& doc, const std::vector<uint8_t>& bin);

}  // namespace tsk
