// KHR_draco_mesh_compression primitives. tinygltf 2.7 decodes them while it parses and trusts the
// extension: an out-of-range bufferView, an attribute id the bitstream does not have, or an attribute
// of more than 4 components make it read or write out of bounds. So the lint decodes the bitstream
// itself (Draco) and checks those before torqueskin's loader may see the file.
#pragma once
#include <cstdint>
#include <string>

#include "lint/accessor_data.h"

namespace tsk::lint {

struct DracoFacts {
  bool ok = false;      // decodes, and tinygltf can map every attribute
  uint64_t points = 0;  // the decoded vertex count (what the accessors' counts become)
  uint64_t faces = 0;
};

// `prim` is a primitive object whose extensions hold KHR_draco_mesh_compression; `attributes` its
// validated attribute → accessor map.
DracoFacts check_draco_primitive(const json& prim, const std::string& pointer, const std::map<std::string, int64_t>& attributes,
                                 const GltfData& data, IssueSink& report);

}  // namespace tsk::lint
