// <torqueskin/runtime_noexcept.h>: the exception boundary for engines built without exceptions.
#include <torqueskin/runtime_noexcept.h>

#include <torqueskin/pose.h>

#include <new>

namespace tsk {
namespace {

// Runs `f`, turning what it throws into false and a message.
template <typename F>
bool guarded(F&& f, std::string* error) noexcept {
  try {
    f();
    return true;
  } catch (const Error& e) {
    if (error) *error = e.what();
  } catch (const std::bad_alloc&) {
    if (error) *error = "out of memory";
  } catch (const std::exception& e) {
    if (error) *error = e.what();
  }
  return false;
}

}  // namespace

bool try_load_fitted_asset(const std::string& path, const FittedAssetOptions& options, FittedAsset& out, std::string* error) noexcept {
  return guarded([&] { out = load_fitted_asset(path, options); }, error);
}

bool try_load_fitted_asset_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                       const FittedAssetOptions& options, FittedAsset& out, std::string* error) noexcept {
  return guarded([&] { out = load_fitted_asset_from_memory(bytes, name, base_dir, options); }, error);
}

bool try_load_pose(const std::string& path, const Skeleton& skeleton, std::vector<Mat4>& out, std::vector<std::string>* warnings,
                   std::string* error) noexcept {
  return guarded([&] { out = load_pose(path, skeleton, warnings); }, error);
}

std::unique_ptr<Evaluator> try_make_evaluator(const FittedAsset& asset, std::string* error) noexcept {
  std::unique_ptr<Evaluator> ev;
  guarded([&] { ev = std::make_unique<Evaluator>(asset.model, asset.geometry, asset.skeleton); }, error);
  return ev;
}

}  // namespace tsk
