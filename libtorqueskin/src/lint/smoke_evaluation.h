// The asset as torqueskin itself loads it (tinygltf, the skeleton, the extension reader, the rig) and
// a smoke evaluation with tsk::Evaluator: at the rest pose and the minimum torque the model must give
// back restPositions. restPositions are first compared to plain LBS at the rest pose (what the
// anchors keep), so a changed rig is told apart from a broken model. Run only on assets whose raw
// checks passed: the loaders trust what those checks established.
#pragma once
#include <string>

#include "extension/mesh_consistency.h"
#include "lint/extension_checks.h"

namespace tsk::lint {

// Tolerances, relative to the bounding-box diagonal of restPositions (measurements in
// docs/lint-codes.md). restPositions match LBS at rest to ~5e-8 (float32 rounding). The model at rest
// and minimum torque is a regression, not an interpolation: valid fits of the samples give it back to
// 5e-4 .. 5e-3 (ridge 0 .. 1), 1e-2 at the largest --ridge; a broken model is off by O(1).
// (kRestPositionsTolerance: extension/mesh_consistency.h, which the loader shares.)
inline constexpr double kRestShapeTolerance = 2e-2;

struct SmokeResult {
  bool ran = false;
  double diagonal = 0.0;
  double rest_positions_deviation = 0.0;  // max |restPositions − LBS at rest| / diagonal
  double rest_shape_deviation = 0.0;      // max |evaluated − restPositions| / diagonal
};

// `bytes`: the whole file; `base_dir`: the folder of a .gltf for external buffers (not read when
// `allow_external` is false). Reports TSK_LOAD_FAILED, TSK_REST_POSITIONS_MISMATCH,
// TSK_REST_SHAPE_NOT_REPRODUCED, TSK_EVALUATION_FAILED.
SmokeResult smoke_evaluate(const std::string& bytes, const std::string& name, const std::string& base_dir, bool allow_external,
                           const ExtensionFinding& finding, Collector& report);

}  // namespace tsk::lint
