// The definition behind the public opaque tsk::GltfDocument (<torqueskin/fitted_asset.h>).
#pragma once
#include <torqueskin/fitted_asset.h>

#include <tiny_gltf.h>

namespace tsk {

struct GltfDocument {
  tinygltf::Model model;
};

}  // namespace tsk
