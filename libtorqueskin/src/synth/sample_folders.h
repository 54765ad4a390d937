// The folder handling every sample generator shares (limb, rig, MakeHuman): creating the output
// folders and removing numbered example files that an earlier, larger run left behind.
#pragma once
#include <filesystem>
#include <set>
#include <string>

namespace tsk::synth {

// Creates `folder` and its parents; throws tsk::Error naming it when that fails.
void make_sample_dir(const std::filesystem::path& folder);

// Removes the NNN.glb files in `folder` whose names are not in `keep`.
void remove_stale_examples(const std::filesystem::path& folder, const std::set<std::string>& keep);

}  // namespace tsk::synth
