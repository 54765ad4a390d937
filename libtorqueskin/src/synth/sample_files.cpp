#include "synth/sample_files.h"

#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "util/gltf_builder.h"

namespace tsk::synth {

namespace fs = std::filesystem;

void make_sample_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) throw Error(p.string() + ": cannot create the output folder (" + ec.message() + ")");
}

void remove_stale_examples(const fs::path& folder, const std::vector<ExampleSpec>& kept) {
  std::set<std::string> keep;
  for (const ExampleSpec& e : kept) keep.insert(fs::path(e.file).filename().string());
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= 4 || name.substr(name.size() - 4) != ".glb") continue;
    const std::string stem = name.substr(0, name.size() - 4);
    if (!std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    if (!keep.count(name)) stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove(p, ec);
}

nlohmann::ordered_json json_number(double v) {
  if (std::abs(v) < 1e15 && v == std::floor(v)) return static_cast<int64_t>(v);
  return v;
}

void write_sample_manifest(const std::string& path, const std::string& rig, const std::string& mesh, const nlohmann::ordered_json& joint,
                           double torque_min, double torque_max, const std::vector<ExampleSpec>& examples) {
  nlohmann::ordered_json m;
  m["rig"] = rig;
  if (!mesh.empty()) m["mesh"] = mesh;
  m["torque"] = {{"joint", joint}, {"min", json_number(torque_min)}, {"max", json_number(torque_max)}, {"unit", "N*m"}};
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ExampleSpec& e : examples) list.push_back({{"file", e.file}, {"torque", json_number(e.torque)}});
  m["examples"] = list;
  write_file_atomic(path, m.dump(2) + "\n");
}

void write_parent_manifests(const fs::path& root, const std::string& rig, const std::string& mesh, const nlohmann::ordered_json& joint,
                            double torque_min, double torque_max, const std::vector<ExampleSpec>& examples) {
  write_sample_manifest((root / "heldout_parent.json").string(), rig, mesh, joint, torque_min, torque_max, examples);
  for (double turn : kParentTurnsDeg) {
    std::vector<ExampleSpec> one_turn;
    for (const ExampleSpec& e : examples)
      if (e.parent_deg == turn) one_turn.push_back(e);
    write_sample_manifest((root / parent_turn_manifest_name(turn)).string(), rig, mesh, joint, torque_min, torque_max, one_turn);
  }
  remove_stale_examples(root / "heldout_parent", examples);
}

std::string parent_turn_manifest_name(double turn_deg) { return "heldout_parent_" + std::to_string(static_cast<int>(turn_deg)) + ".json"; }

void check_sample_outputs(const fs::path& root, const std::vector<std::string>& files) {
  for (const std::string& f : files) check_output_against_inputs((root / f).string());
}

}  // namespace tsk::synth
