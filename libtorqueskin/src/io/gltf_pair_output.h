// Publishes a .gltf and its .bin so that a reader sees the old pair or the new pair, never a mix:
// - a fresh output (no STEM.gltf and no STEM.bin in the folder) gets STEM.bin, written before the
//   .gltf, so the .gltf never names a buffer that is not complete;
// - replacing an existing .gltf (or beside a STEM.bin some other file may use), the new buffer is
//   written under a content-derived name, STEM-<16 hex digits>.bin, then the .gltf is renamed over
//   the old one, and only then is the old .gltf's own buffer removed (when it was one of these names
//   and no input of this process).
// Each file is written through io/output_file (atomic, checked against the inputs).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "util/gltf_builder.h"

namespace tsk {

// Sets json.buffers[0].uri to the buffer's name and writes both files. Throws tsk::FileError.
void write_gltf_pair(const std::string& gltf_path, ojson json, const std::vector<uint8_t>& bin);

}  // namespace tsk
