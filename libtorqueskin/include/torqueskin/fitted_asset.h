// A fitted asset loaded for evaluation: its node hierarchy, the skinned mesh's geometry and the
// TSK_torque_skinning model — everything an Evaluator (evaluate.h) or the GPU packer (gpu_blob.h) needs.
//
// Inputs: a .glb/.gltf written by write_fitted_asset (fit.h) or any file carrying the extension, from
// a path or from memory; FittedAssetOptions picks the node when several carry the extension.
// Outputs: FittedAsset. Shapes: skeleton arrays per glTF node; geometry arrays per glTF vertex of the
// mesh node (model.mesh_node); the model's arrays as model.h states.
#pragma once
#include <torqueskin/model.h>

#include <memory>
#include <string>
#include <vector>

#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

// The parsed glTF document the asset was read from (opaque; defined inside the library).
struct GltfDocument;

struct FittedAsset {
  std::string file;
  std::shared_ptr<const GltfDocument> document;
  Skeleton skeleton;
  MeshGeometry geometry;
  TorqueModel model;
  std::vector<std::string> warnings;
};

struct FittedAssetOptions {
  // The node carrying TSK_torque_skinning to load: its name, or a decimal node index. Empty: the
  // only node that carries it.
  std::string node;
};

// Throws tsk::Error naming the file when it is not a fitted asset, its extension is inconsistent, or
// several nodes carry the extension and options.node does not pick one.
FittedAsset load_fitted_asset(const std::string& path, const FittedAssetOptions& options = {});

// The same from the file's bytes. `name` is used in messages (and tells nothing about the format: GLB
// is recognised by its magic); `base_dir` resolves a .gltf's relative buffer URIs ("" = none expected).
FittedAsset load_fitted_asset_from_memory(const std::string& bytes, const std::string& name, const std::string& base_dir,
                                          const FittedAssetOptions& options = {});

}  // namespace tsk
