// EXT_meshopt_compression input for the whole asset: every compressed bufferView decoded into the
// bytes its accessors read, so that tinygltf and everything after it see a plain glTF. Used by
// load_gltf / load_gltf_from_memory (io/gltf_load.h) before tinygltf parses, and by
// load_asset_document (io/asset_document.h), whose outputs are then written uncompressed.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "util/gltf_builder.h"  // ojson

namespace tsk {

// Whether the asset has a bufferView carrying EXT_meshopt_compression.
bool uses_meshopt(const ojson& doc);

// Decodes each compressed bufferView of `doc` from `buffers` (the bytes of doc["buffers"][i], index
// for index; a fallback buffer without a URI has none) into a new buffer of its own appended to both,
// points the view at it and removes the view's extension; then drops the buffers no bufferView
// references any more (fallback and compressed-only buffers), renumbering the views. With
// `drop_declarations` EXT_meshopt_compression also leaves extensionsUsed/extensionsRequired (an
// output written from `doc` is no longer compressed). Throws tsk::Error "NAME: /bufferViews/i/...:
// what; what to do" for a view that breaks the extension's rules, compressed bytes that are not
// there, a bitstream that does not decode, a view without the extension on a fallback buffer that
// has no data, or decoded data more than kMeshoptMaxExpansion times the asset's bytes.
void decode_meshopt_buffers(ojson& doc, std::vector<std::string>& buffers, const std::string& name, bool drop_declarations);

// For the tinygltf loader: when `bytes` (a .gltf or .glb named `name`, already through
// check_gltf_bytes) use EXT_meshopt_compression, the same asset as a GLB with the compressed views
// decoded and every buffer merged into its one BIN chunk (extensionsUsed/Required kept: inspect reports
// them); nullopt when they do not (or the JSON does not parse: the parser reports it). External
// buffers are read through `read_uri(uri, where)`, which applies the load policy and throws
// tsk::Error; `where` is "NAME: /buffers/i/uri".
std::optional<std::string> decode_meshopt_glb(const std::string& bytes, const std::string& name,
                                              const std::function<std::string(const std::string&, const std::string&)>& read_uri);

}  // namespace tsk
