// An asset as raw JSON plus one binary buffer, for writing outputs that keep everything of the input
// that this tool does not own: the JSON is nlohmann::ordered_json (key order kept, so output bytes are
// deterministic), every buffer of the input (GLB BIN chunk, data URIs, external .bin files) is merged
// into buffer 0 with the bufferViews rebased, and images referenced by relative URIs are embedded
// (io/embed_images.h), so that an output is complete in any folder.
#pragma once
#include <string>
#include <vector>

#include "io/meshopt_asset.h"
#include "util/gltf_builder.h"

namespace tsk {

struct AssetDocument {
  ojson json;
  std::vector<uint8_t> bin;  // the bytes of buffer 0 (all buffers merged)
  std::string source_dir;    // folder of the source file, for relative URIs
  // The input's EXT_meshopt_compression, decoded at load: how each compressed view was compressed, and
  // where the extension stood in extensionsUsed / extensionsRequired (-1: not there). Only
  // save_asset_document with AssetSaveOptions::meshopt uses them.
  std::vector<MeshoptViewRecord> meshopt_views;
  int64_t meshopt_used_at = -1;
  int64_t meshopt_required_at = -1;
};

struct AssetSaveOptions {
  // Compress again the views the input had compressed with EXT_meshopt_compression (same mode,
  // filter NONE: the decoded values, losslessly; io/meshopt_asset.h encode_meshopt_buffers), the
  // uncompressed layout in a uri-less fallback buffer; views added since stay plain.
  bool meshopt = false;
};

// Reads a .gltf or .glb, embedding its external images. Throws tsk::Error naming the file and what is wrong.
AssetDocument load_asset_document(const std::string& path);

// Writes `doc` as .glb (one file) or .gltf (+ its .bin, io/gltf_pair_output.h), chosen by the extension
// of `path`, atomically. Without options the views are written as they are (uncompressed).
MeshoptEncodeSummary save_asset_document(AssetDocument doc, const std::string& path, const AssetSaveOptions& options = {});

// Standard base64 (RFC 4648) decoding of a data URI's payload; throws tsk::Error on bad input.
std::vector<uint8_t> decode_base64(const std::string& text, const std::string& what);

}  // namespace tsk
