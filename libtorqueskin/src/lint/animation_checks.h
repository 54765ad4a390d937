// The asset's animations in `torqueskin lint`: every clip checked against each model found, by the
// same reader the loader uses (animation/clip_reader.h), so lint reports an error exactly where
// load_fitted_asset refuses (TSK_ANIMATION_* codes, /animations/i/channels/j pointers).
#pragma once
#include <vector>

#include "lint/accessor_data.h"
#include "lint/extension_checks.h"

namespace tsk::lint {

void check_animations(const json& doc, const GltfData& data, const std::vector<ExtensionFinding>& findings, Collector& report);

}  // namespace tsk::lint
