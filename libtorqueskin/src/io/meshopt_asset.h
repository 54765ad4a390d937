// EXT_meshopt_compression input for the whole asset: every compressed bufferView decoded into the
// bytes its accessors read, so that tinygltf and everything after it see a plain glTF. Used by
// load_gltf / load_gltf_from_memory (io/gltf_load.h) before tinygltf parses, and by
// load_asset_document (io/asset_document.h), whose outputs are then written uncompressed.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/meshopt_decode.h"
#include "util/gltf_builder.h"  // ojson

namespace tsk {

// Whether the asset has a bufferView carrying EXT_meshopt_compression.
bool uses_meshopt(const ojson& doc);

// How the input compressed one bufferView (index `view`), remembered by the decoder so that a writer
// can compress it again (encode_meshopt_buffers).
struct MeshoptViewRecord {
  size_t view = 0;
  MeshoptMode mode = MeshoptMode::Attributes;
  MeshoptFilter filter = MeshoptFilter::None;  // the input's; the decoded bytes are the filtered-back values
  uint64_t count = 0;
  uint64_t stride = 0;
};

// Decodes each compressed bufferView of `doc` from `buffers` (the bytes of doc["buffers"][i], index
// for index; a fallback buffer without a URI has none) into a new buffer of its own appended to both,
// points the view at it and removes the view's extension; then drops the buffers no bufferView
// references any more (fallback and compressed-only buffers), renumbering the views. With
// `drop_declarations` EXT_meshopt_compression also leaves extensionsUsed/extensionsRequired (an
// output written from `doc` is no longer compressed). Throws tsk::Error "NAME: /bufferViews/i/...:
// what; what to do" for a view that breaks the extension's rules, compressed bytes that are not
// there, a bitstream that does not decode, a view without the extension on a fallback buffer that
// has no data, or decoded data more than kMeshoptMaxExpansion times the asset's bytes.
// With `records`, each decoded view's compression is appended to it (view indices do not change).
void decode_meshopt_buffers(ojson& doc, std::vector<std::string>& buffers, const std::string& name, bool drop_declarations,
                            std::vector<MeshoptViewRecord>* records = nullptr);

struct MeshoptEncodeSummary {
  size_t views = 0;         // bufferViews written compressed
  size_t unfiltered = 0;    // of those, views the input had filtered (written with filter NONE)
  size_t left_plain = 0;    // remembered views written uncompressed (changed since, or not lossless)
  size_t bytes_before = 0;  // the buffer's bytes before and after
  size_t bytes_after = 0;
};

// The writer's side, for a document whose every bufferView is in buffer 0 (`bin`): each view of
// `records` that still holds count x stride bytes of its mode's layout is compressed again with the same
// mode and filter NONE (lossless: encode_meshopt_view checks that it decodes back to the same bytes),
// its compressed bytes stored in buffer 0 and its view moved to a uri-less fallback buffer 1
// (extensions.EXT_meshopt_compression.fallback); every other view is copied into the new buffer 0 at
// the same offset modulo 16 (alignment kept). When a view was compressed, EXT_meshopt_compression is
// inserted into extensionsUsed at `used_at` (clamped) and, when `required_at` >= 0, into
// extensionsRequired. Nothing changes when no view can be compressed. Deterministic.
MeshoptEncodeSummary encode_meshopt_buffers(ojson& doc, std::vector<uint8_t>& bin, const std::vector<MeshoptViewRecord>& records,
                                            int64_t used_at, int64_t required_at);

// For the tinygltf loader: when `bytes` (a .gltf or .glb named `name`, already through
// check_gltf_bytes) use EXT_meshopt_compression, the same asset as a GLB with the compressed views
// decoded and every buffer merged into its one BIN chunk (extensionsUsed/Required kept: inspect reports
// them); nullopt when they do not (or the JSON does not parse: the parser reports it). External
// buffers are read through `read_uri(uri, where)`, which applies the load policy and throws
// tsk::Error; `where` is "NAME: /buffers/i/uri".
std::optional<std::string> decode_meshopt_glb(const std::string& bytes, const std::string& name,
                                              const std::function<std::string(const std::string&, const std::string&)>& read_uri);

}  // namespace tsk
