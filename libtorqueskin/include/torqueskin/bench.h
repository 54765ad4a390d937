// The deterministic animation the benchmarks play (CPU `torqueskin bench` and the GPU bench): every
// feature joint swings around its rest rotation, so each frame exercises the whole free region.
//
// Input: a FittedAsset (fitted_asset.h). Output: `count` poses, each one Mat4 local transform per node
// of asset.skeleton (the array Evaluator::evaluate takes).
#pragma once
#include <torqueskin/fitted_asset.h>

#include <vector>

namespace tsk {

std::vector<std::vector<Mat4>> benchmark_poses(const FittedAsset& asset, int count);

}  // namespace tsk
