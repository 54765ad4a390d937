// The fit manifest (schemas/examples.schema.json): the rig, the torque joint and range, the examples.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace tsk {

struct ManifestExample {
  std::string file;  // resolved against the manifest's folder
  double torque = 0.0;
};

struct Manifest {
  std::string path;          // the manifest file itself
  std::string rig;           // resolved path
  std::string mesh;          // skinned mesh node name; empty = the only skinned mesh node
  std::string torque_joint;  // node name, or a decimal node index
  std::optional<double> torque_min, torque_max;
  std::string unit = "N*m";
  std::vector<ManifestExample> examples;
};

// Reads and checks a manifest. Throws tsk::Error naming the file and the JSON pointer of the problem.
Manifest read_manifest(const std::string& path);

}  // namespace tsk
