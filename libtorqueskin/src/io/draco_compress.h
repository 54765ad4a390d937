// KHR_draco_mesh_compression for one mesh of an AssetDocument (`torqueskin fit --draco`).
//
// TSK_torque_skinning keys its per-vertex data (weldMap, ...) to the glTF vertex order, so every
// primitive is encoded with Draco's sequential encoder, point i = glTF vertex i (identity mapping, no
// deduplication of points or values), faces = the index triples in order. Each bitstream is decoded
// again before the document is touched, and must give back the same point count, the same faces and,
// per attribute, the same bytes (or, for quantized POSITION, values within one quantization step).
//
// No uncompressed fallback is kept: the attribute and index accessors keep count, componentType,
// type, normalized and min/max but lose their bufferView; bufferViews nothing else uses are removed
// (and their bytes, in 16-byte multiples so every later offset keeps its alignment);
// KHR_draco_mesh_compression goes into extensionsUsed and extensionsRequired.
#pragma once
#include <string>

#include "io/asset_document.h"

namespace tsk {

struct DracoOptions {
  // Quantization of POSITION: 0 = none (the floats are stored exactly, uncompressed inside the
  // bitstream); 1..30 = that many bits over the primitive's largest extent. Every other attribute is
  // stored exactly: Draco compresses integer attributes (JOINTS, normalized colours/weights) losslessly
  // and keeps unquantized floats (NORMAL, TEXCOORD, WEIGHTS, TANGENT) bit for bit.
  int position_bits = 0;
};

struct DracoSummary {
  int primitives = 0;           // compressed primitives
  size_t bin_bytes_before = 0;  // size of buffer 0 before and after
  size_t bin_bytes_after = 0;
};

// Compresses every primitive of doc.json["meshes"][mesh] in place. `file` names the asset in messages.
// Throws tsk::Error (file + JSON pointer + what to do) and leaves `doc` unchanged when a primitive
// cannot be compressed faithfully: morph targets, a mode other than triangles, accessors shared with
// anything else, matrix or unknown attribute types, or a bitstream that does not decode back exactly.
// Primitives that already carry KHR_draco_mesh_compression are left as they are.
DracoSummary draco_compress_mesh(AssetDocument& doc, int mesh, const std::string& file, const DracoOptions& options = {});

}  // namespace tsk
