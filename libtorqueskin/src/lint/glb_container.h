// The file container: a GLB (12-byte header, JSON chunk, optional BIN chunk) or plain JSON text.
// Checked byte by byte as the Khronos validator does (GLB_* codes with byte offsets) before anything
// parses it, so a truncated or corrupt header is reported precisely instead of as a loader failure.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "lint/report.h"

namespace tsk::lint {

struct Container {
  bool is_glb = false;
  bool ok = false;          // a JSON text was found (the GLB structure may still have errors)
  std::string_view json;    // the JSON text (a view into the file's bytes)
  int64_t json_offset = 0;  // where it starts in the file
  bool has_bin = false;
  std::string_view bin;  // the BIN chunk's data
  int64_t bin_offset = 0;
};

// `bytes` must outlive the result. `named_glb`: the file name ends in .glb (a .glb that is not binary
// glTF is reported rather than parsed as JSON).
Container read_container(const std::string& bytes, bool named_glb, Collector& out);

}  // namespace tsk::lint
