// EXT_meshopt_compression, one bufferView at a time: reading the extension object of a bufferView,
// checking it against the extension's rules and the parent bufferView, and decoding its bytes with
// Debian's libmeshoptimizer (meshopt_decodeVertexBuffer / IndexBuffer / IndexSequence and the
// OCTAHEDRAL, QUATERNION, EXPONENTIAL filters). Shared by the loaders (io/meshopt_asset.h) and lint.
// Nothing is allocated from a size the file claims: a view may decode to at most
// kMeshoptMaxExpansion times its compressed bytes (the bitstream cannot expand further), which
// callers check before they reserve the output.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace tsk {

inline constexpr const char* kMeshoptExtension = "EXT_meshopt_compression";

// Mode 0 spends at least 2 header bits per 16 bytes of output (all-zero groups); the index codecs
// spend at least one byte per triangle or index. So no valid stream decodes to more than 64 times its size.
inline constexpr uint64_t kMeshoptMaxExpansion = 64;

enum class MeshoptMode { Attributes, Triangles, Indices };
enum class MeshoptFilter { None, Octahedral, Quaternion, Exponential };

// The extension object of a bufferView, checked.
struct MeshoptView {
  uint64_t buffer = 0;       // buffer holding the compressed bytes
  uint64_t byte_offset = 0;  // of the compressed bytes in that buffer
  uint64_t byte_length = 0;  // compressed bytes
  uint64_t byte_stride = 0;  // bytes per decoded element
  uint64_t count = 0;        // decoded elements
  MeshoptMode mode = MeshoptMode::Attributes;
  MeshoptFilter filter = MeshoptFilter::None;
  uint64_t decoded_size() const { return byte_stride * count; }  // both bounded by the reader: no overflow
};

// What is wrong with a compressed view: `pointer` relative to the bufferView ("/extensions/
// EXT_meshopt_compression/byteStride", or "" for the view itself) and a sentence saying what.
struct MeshoptProblem {
  std::string pointer;
  std::string message;
};

// Reads and checks `view_json` (a bufferView object carrying the extension) against the extension's
// rules: required properties and their types, mode and filter names, the stride rules of each mode
// and filter, count × byteStride equal to the parent byteLength, a parent byteStride equal to the
// extension's, and the expansion bound. `buffer_count` bounds the buffer index. False with `problem`
// set on the first violation. Instantiated for nlohmann::json and nlohmann::ordered_json.
template <class Json>
bool read_meshopt_view(const Json& view_json, uint64_t buffer_count, MeshoptView& out, MeshoptProblem& problem);

// Decodes `compressed` (exactly view.byte_length bytes) into `out` (view.decoded_size() bytes) and
// applies the filter. False with `problem` set when the bitstream is malformed (the library's verdict).
bool decode_meshopt_view(const MeshoptView& view, const unsigned char* compressed, unsigned char* out, MeshoptProblem& problem);

// Encodes `count` elements of `stride` bytes at `data` in `mode` (vertex codec version 0, index codec
// version 1, as the extension's bitstream specifies) into `out`, and decodes the result again: true only
// when it decodes to exactly the same bytes (so a writer never stores data that reads back otherwise,
// e.g. a TRIANGLES stream whose corners the codec would rotate). No filter is applied. Refuses (false)
// strides and counts the mode does not allow.
bool encode_meshopt_view(MeshoptMode mode, uint64_t count, uint64_t stride, const unsigned char* data, std::string& out);

// Whether the bufferView object carries the extension.
template <class Json>
bool has_meshopt_extension(const Json& view_json);

// Whether a buffer object is marked `extensions.EXT_meshopt_compression.fallback: true`.
template <class Json>
bool is_meshopt_fallback_buffer(const Json& buffer_json);

}  // namespace tsk
