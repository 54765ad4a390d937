// The deterministic animation the benchmarks play (CPU `torqueskin bench` and the GPU bench): every
// feature joint swings around its rest rotation, so each frame exercises the whole free region.
#pragma once
#include <torqueskin/fitted_asset.h>

#include <vector>

namespace tsk {

// `count` poses: local transforms for every node of the asset.
std::vector<std::vector<Mat4>> benchmark_poses(const FittedAsset& asset, int count);

}  // namespace tsk
