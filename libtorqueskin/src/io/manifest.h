// The fit manifest (schemas/examples.schema.json): the rig, the torque joint and range, the examples.
// (Manifest itself is public: <torqueskin/examples.h>.)
#pragma once
#include <torqueskin/examples.h>

#include <string>

namespace tsk {

// Reads and checks a manifest. Throws tsk::Error naming the file and the JSON pointer of the problem.
Manifest read_manifest(const std::string& path);

// The same from the manifest's text; `path` names it in messages and its folder resolves the URIs.
Manifest parse_manifest(const std::string& text, const std::string& path);

}  // namespace tsk
