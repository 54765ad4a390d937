// The one rule for which morph weights shape a mesh instance (glTF 2.0, "Morphing"): the node's
// `weights` override its mesh's default `weights`; neither means every target at 0. The loader
// (read_mesh_geometry, so the load-time weld and rest-position checks), inspect and lint's weld check
// all take their weights from here, so no asset is refused by one and passed by the other.
#pragma once
#include <nlohmann/json_fwd.hpp>

#include <vector>

namespace tsk {

// `node_weights` when it holds any weight, else `mesh_weights` (an empty array counts as absent: the
// loader cannot tell it from a missing one).
const std::vector<double>& instance_morph_weights(const std::vector<double>& node_weights, const std::vector<double>& mesh_weights);

// A JSON `weights` value as the loader reads it: the leading numbers of an array (reading stops at
// the first entry that is not a number); nothing for a missing value or one that is not an array.
std::vector<double> morph_weights_from_json(const nlohmann::json* weights);

}  // namespace tsk
