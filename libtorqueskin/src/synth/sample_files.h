// What every sample generator (limb, rig, MakeHuman) writes the same way: the output folders, the
// removal of numbered example files an earlier, larger run left behind, and the manifests.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "synth/limb_samples.h"

namespace tsk::synth {

// Creates `folder` and its parents; throws tsk::Error naming it when that fails.
void make_sample_dir(const std::filesystem::path& folder);

// Removes the NNN.glb files in `folder` that none of `kept` names (by file name).
void remove_stale_examples(const std::filesystem::path& folder, const std::vector<ExampleSpec>& kept);

// A JSON number that prints as an integer when the value is one (manifests read "torque": 10).
nlohmann::ordered_json json_number(double v);

// Writes a manifest (schemas/examples.schema.json, 2-space indent, keys in the schema's order)
// atomically. `mesh` empty leaves "mesh" out; `joint` is a node name or a node index.
void write_sample_manifest(const std::string& path, const std::string& rig, const std::string& mesh, const nlohmann::ordered_json& joint,
                           double torque_min, double torque_max, const std::vector<ExampleSpec>& examples);

// The parent-joint held-out manifests (plan_parent_heldout): heldout_parent.json with every example,
// heldout_parent_30.json / heldout_parent_60.json with those of one turn each, so `eval --heldout`
// reports each turn on its own.
void write_parent_manifests(const std::filesystem::path& root, const std::string& rig, const std::string& mesh,
                            const nlohmann::ordered_json& joint, double torque_min, double torque_max,
                            const std::vector<ExampleSpec>& examples);

// "heldout_parent_30.json": the manifest of one parent turn (write_parent_manifests).
std::string parent_turn_manifest_name(double turn_deg);

// Refuses (tsk::FileError, exit 2) before any file is written when one of `files` (relative to `root`)
// is a file this process read: a generator that reads files (MakeHuman's --data) must not replace
// them, whether -o is that folder or holds links to its files.
void check_sample_outputs(const std::filesystem::path& root, const std::vector<std::string>& files);

}  // namespace tsk::synth
