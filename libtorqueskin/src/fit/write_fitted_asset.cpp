// write_fitted_asset: the rig's document plus the TSK_torque_skinning extension (and Draco, when asked).
#include <torqueskin/fit.h>

#include "extension/tsk_extension.h"
#include "io/asset_document.h"
#include "io/draco_compress.h"

namespace tsk {
namespace {

// A channel that moves no triangle would be written as zero-count accessors, which glTF forbids
// (accessor.count ≥ 1): refused before any byte is written. Its torque had no significant effect on
// the examples' shapes (the screening of docs/method.md §13), so the model does not need it.
void refuse_channels_without_triangles(const TorqueModel& model, const ojson& json, const std::string& output) {
  for (size_t k = 0; k < model.channels.size(); ++k) {
    if (!model.channels[k].triangles.empty()) continue;
    const int node = model.channels[k].node;
    std::string joint = "node " + std::to_string(node);
    if (json.contains("nodes") && node >= 0 && static_cast<size_t>(node) < json["nodes"].size() && json["nodes"][node].contains("name") &&
        json["nodes"][node]["name"].is_string())
      joint = "'" + json["nodes"][node]["name"].get<std::string>() + "'";
    throw Error(output + ": not written: torque channel " + std::to_string(k) + " (joint " + joint +
                ") affects no triangle: its torque has no significant effect on the examples' shapes "
                "(docs/method.md §13); remove it from the manifest's \"torques\" (and from each example's "
                "\"torque\"), or give examples whose shapes change with it");
  }
}

}  // namespace

FittedAssetWriteSummary write_fitted_asset(const std::string& rig_path, const TorqueModel& model, const std::string& output,
                                           const FittedAssetWriteOptions& options) {
  FittedAssetWriteSummary summary;
  AssetDocument doc = load_asset_document(rig_path);
  refuse_channels_without_triangles(model, doc.json, output);
  GltfBuilder builder(doc.json, doc.bin, 0);
  try {
    write_tsk_extension(doc.json, builder, model);
  } catch (const Error& e) {  // a non-finite model value: refused before any byte is written
    throw Error(output + ": not written: the fitted model is not finite: " + e.what() +
                "; an input (the rig or an example) holds a value the fit cannot use; check them with `torqueskin inspect`");
  }
  builder.finish();
  if (options.draco) {
    // After the extension is written: its per-vertex data is keyed to the order Draco must keep.
    const ojson& node = doc.json["nodes"][model.mesh_node];
    const DracoSummary d = draco_compress_mesh(doc, node.value("mesh", -1), rig_path);
    summary.draco_primitives = d.primitives;
    summary.bin_bytes_before = d.bin_bytes_before;
    summary.bin_bytes_after = d.bin_bytes_after;
  }
  AssetSaveOptions save;
  save.meshopt = options.meshopt;
  const MeshoptEncodeSummary m = save_asset_document(std::move(doc), output, save);
  summary.meshopt_views = m.views;
  summary.meshopt_unfiltered_views = m.unfiltered;
  return summary;
}

}  // namespace tsk
