// Buffers, bufferViews and accessors of the raw glTF JSON: each resolved (GLB BIN chunk, base64 data
// URI, or a file beside the .gltf), checked against the glTF rules (bounds, alignment, strides,
// component types, sparse substitution) with the validator's codes, and then readable without any
// unchecked index: a read of an accessor that failed a check returns false instead of touching bytes.
// Every FLOAT accessor is scanned for NaN/Infinity (ACCESSOR_INVALID_FLOAT).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lint/glb_container.h"
#include "lint/json_checks.h"

namespace tsk::lint {

enum : int { kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126 };

struct AccessorDesc {
  bool usable = false;     // every element can be read
  int component_type = 0;  // 0 when invalid
  int components = 0;      // 1 (SCALAR) .. 16 (MAT4); 0 when the type is invalid
  std::string type;        // "SCALAR", "VEC3", ... as written
  uint64_t count = 0;
  bool normalized = false;
  bool sparse = false;
  bool has_view = false;
  bool view_has_stride = false, view_has_target = false;  // the bufferView declares byteStride / target
  // Layout of the dense data (when has_view).
  std::string_view bytes;  // from the accessor's first byte to the end of its bufferView
  size_t stride = 0, component_size = 0;
  int rows = 1;  // matrix rows (column padding: glTF aligns matrix columns to 4 bytes)
  size_t column_stride = 0;
  // Sparse substitution.
  std::string_view sparse_indices, sparse_values;
  int sparse_index_type = 0;
  uint64_t sparse_count = 0;
};

class GltfData {
 public:
  // `container` and its bytes must outlive this object. `base_dir`: folder of the .gltf for
  // relative buffer URIs; with `allow_external` false no file is opened (FILE_NOT_FOUND instead).
  GltfData(const json& doc, const Container& container, const std::string& base_dir, bool allow_external, Collector& report);

  size_t accessor_count() const { return accessors_.size(); }
  // nullptr when `index` is not an accessor.
  const AccessorDesc* accessor(int64_t index) const;
  // count × components values; normalized integers mapped as glTF defines. False when unusable.
  bool read_doubles(int64_t index, std::vector<double>& out) const;
  // count × components unsigned integers; false unless usable, non-normalized UNSIGNED_BYTE/SHORT/INT.
  bool read_uints(int64_t index, std::vector<uint32_t>& out) const;
  size_t view_count() const { return views_.size(); }
  // The bytes of a bufferView that passed its checks and whose buffer is all there; empty otherwise.
  std::string_view view_data(int64_t view) const;
  // Total bytes of the loaded buffers.
  uint64_t buffer_bytes() const { return buffer_bytes_; }

 private:
  struct Buffer {
    bool loaded = false;
    bool fallback = false;  // an EXT_meshopt_compression fallback buffer without data
    uint64_t byte_length = 0;
    std::string_view data;  // the bytes that are there (may be shorter than byte_length)
  };
  struct View {
    bool ok = false;
    uint64_t offset = 0, length = 0, stride = 0;
    bool has_stride = false, has_target = false;
    std::string_view data;  // empty unless the whole view is present
  };
  void load_buffers(const json& doc, const Container& c, const std::string& base_dir, bool allow_external);
  void load_views(const json& doc);
  // An EXT_meshopt_compression view (io/meshopt_decode.h): checked, decoded into owned_ (TSK_MESHOPT_INVALID otherwise).
  void decode_meshopt(const json& v, const std::string& ptr, View& view);
  void load_accessors(const json& doc);
  // One accessor: its fields, layout, place in its bufferView and sparse substitution; usable when all hold.
  void load_accessor(const json& j, const std::string& ptr, AccessorDesc& a);
  // The accessor's own properties, checked, into `a`; false when it cannot be read.
  bool read_accessor_fields(const json& j, const std::string& ptr, AccessorDesc& a, int64_t& view, int64_t& offset);
  // Rows and column stride (matrix columns start on 4-byte boundaries); returns the element's byte length.
  static size_t element_layout(AccessorDesc& a);
  // The accessor's bytes within its bufferView (or the viewless size limit); false when it does not fit.
  bool place_accessor(const std::string& ptr, AccessorDesc& a, int64_t view, int64_t offset, size_t elem);
  // Sparse indices and values within their views and the accessor; false when unusable or mistyped.
  bool load_sparse(const json& j, const std::string& ptr, AccessorDesc& a, size_t elem);
  void check_floats();

  Collector& report_;
  Props props_;
  std::vector<std::unique_ptr<std::string>> owned_;
  std::vector<Buffer> buffers_;
  std::vector<View> views_;
  std::vector<AccessorDesc> accessors_;
  uint64_t buffer_bytes_ = 0;
  uint64_t meshopt_decoded_ = 0;  // bytes decoded so far, bounded by kMeshoptMaxExpansion × buffer_bytes_
};

}  // namespace tsk::lint
