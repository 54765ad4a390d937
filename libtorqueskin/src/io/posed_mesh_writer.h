// Writing a posed result: a static mesh node named like the rig's mesh node, with the rig's
// primitives, vertex count and order, world-space POSITION and NORMAL, and the rig's indices.
#pragma once
#include <string>
#include <vector>

namespace tsk {

struct FittedAsset;

void write_posed_mesh(const std::string& path, const FittedAsset& asset, const std::vector<float>& positions, const std::vector<float>& normals);

}  // namespace tsk
