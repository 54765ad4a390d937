// The runtime for engines built without exceptions (-fno-exceptions): the same operations as
// fitted_asset.h, pose.h and evaluate.h, each reporting failure by its return value and a message
// instead of throwing. The library itself is built with exceptions; these catch every tsk::Error
// (and std::bad_alloc) at the boundary.
//
//   tsk::FittedAsset asset;  std::string error;
//   if (!tsk::try_load_fitted_asset(path, {}, asset, &error)) { log(error); return; }
//   std::unique_ptr<tsk::Evaluator> ev = tsk::try_make_evaluator(asset, &error);
//   ev->evaluate(local, torque, positions, normals);   // never throws, never allocates
//
// Every function leaves its outputs unspecified on failure and writes the message (a complete
// sentence naming the file, as tsk::Error's) to *error when error is not null.
#pragma once
#include <torqueskin/evaluate.h>
#include <torqueskin/fitted_asset.h>

#include <memory>
#include <string>
#include <vector>

namespace tsk {

bool try_load_fitted_asset(const std::string& path, const FittedAssetOptions& options, FittedAsset& out, std::string* error) noexcept;

bool try_load_fitted_asset_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                       const FittedAssetOptions& options, FittedAsset& out, std::string* error) noexcept;

// Local transforms of every node of `skeleton` from a pose file (see load_pose in pose.h).
bool try_load_pose(const std::string& path, const Skeleton& skeleton, std::vector<Mat4>& out, std::vector<std::string>* warnings,
                   std::string* error) noexcept;

// An evaluator for `asset` (which must outlive it), or null.
std::unique_ptr<Evaluator> try_make_evaluator(const FittedAsset& asset, std::string* error) noexcept;

}  // namespace tsk
