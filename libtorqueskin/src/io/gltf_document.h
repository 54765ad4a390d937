// The definition behind the public opaque tsk::GltfDocument (<torqueskin/fitted_asset.h>).
#pragma once
#include <torqueskin/fitted_asset.h>

#include <tiny_gltf.h>

#include <vector>

#include "animation/clip.h"

namespace tsk {

struct GltfDocument {
  tinygltf::Model model;
  std::vector<Clip> clips;  // every animation, read and checked against the loaded model (animation/clip_reader.h)
};

}  // namespace tsk
