// Fitting a torque-skinning model from examples (the paper §III; docs/method.md §§2–5, 8), and writing
// the fitted asset.
//
// Inputs: an ExampleSet (examples.h: the rig and the example poses/shapes), FitOptions.
// Outputs: a TorqueModel (model.h: every array as the TSK_torque_skinning extension stores it) and,
// optionally, a FitReport; write_fitted_asset writes the rig with the model as a .glb/.gltf.
//
// Shapes: FitReport's tau_hat, w_r, w_s have one entry per training example (manifest order).
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/model.h>

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace tsk {

struct FitOptions {
  Formulation formulation = Formulation::LbsRelative;
  int fr_degree = 2, fs_degree = 2;  // blend polynomial degrees, 1..3
  double anchor_threshold = 0.003;   // anchors: LBS error ≤ this × the largest (docs/method.md §8, §10)
  int free_rings = 1;                // rings of neighbours added around the free region
  double ridge = 1e-2;               // relative ridge of the predictors
  int threads = 0;                   // 0 = all cores
  // Called with a stage name and its completed fraction (0..1); may be empty.
  std::function<void(const char* stage, double fraction)> progress;
};

struct FitReport {
  std::vector<std::pair<std::string, double>> stage_seconds;
  size_t anchors = 0, free = 0, active_triangles = 0;
  std::vector<double> tau_hat, w_r, w_s;  // per training example
  // Several torque channels: per channel (manifest order), the same per training example (tau_hat,
  // w_r, w_s above hold channel 0's); empty for one channel.
  std::vector<std::vector<double>> channel_tau_hat, channel_w_r, channel_w_s;
  // The alternating fit of predictors and weights (lbs-relative and rest): its objective per iteration.
  std::vector<double> objective;
  std::vector<std::string> warnings;  // about the fit (each names the manifest)
};

// Fits the model on every example of `set`. Throws tsk::Error (naming the manifest) when the
// examples cannot support the requested degrees or the torque range.
TorqueModel fit_model(const ExampleSet& set, const FitOptions& options, FitReport* report = nullptr);

struct FittedAssetWriteOptions {
  // Compress the skinned mesh with KHR_draco_mesh_compression (sequential encoder, lossless: the
  // glTF vertex order the extension is keyed to is kept). Throws tsk::Error when a primitive
  // cannot be compressed faithfully (morph targets, shared accessors, ...).
  bool draco = false;
  // Compress again, with EXT_meshopt_compression, the bufferViews the rig file had compressed with it
  // (same mode, filter NONE, lossless; a uri-less fallback buffer holds the uncompressed layout); the
  // extension's own views stay plain. Without it a meshopt rig is written uncompressed.
  bool meshopt = false;
};

struct FittedAssetWriteSummary {
  int draco_primitives = 0;     // primitives compressed (with draco)
  size_t bin_bytes_before = 0;  // the binary buffer before and after compression (with draco)
  size_t bin_bytes_after = 0;
  size_t meshopt_views = 0;             // views written compressed (with meshopt)
  size_t meshopt_unfiltered_views = 0;  // of those, views the rig had filtered (now filter NONE)
};

// Writes the fitted asset: the rig file `rig_path` kept as it is (every buffer merged into one,
// images referenced by URI embedded) plus the TSK_torque_skinning extension on model.mesh_node; .glb or .gltf
// (+ "<stem>.bin") by the extension of `output`, written atomically. The bytes depend only on the
// inputs. Throws tsk::Error naming the file.
FittedAssetWriteSummary write_fitted_asset(const std::string& rig_path, const TorqueModel& model, const std::string& output,
                                           const FittedAssetWriteOptions& options = {});

}  // namespace tsk
