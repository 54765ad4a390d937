// TSK_torque_skinning in `torqueskin lint`: where the extension may sit and how it is declared
// (misplaced, missing, several, undeclared, required), then the one extension reader
// (extension/extension_reader.h) with lint's collecting sink, then the cross-check the reader cannot
// do: welded glTF vertices against the mesh's bind positions. What could be read is returned as a
// TorqueModel for the numeric checks and the smoke evaluation.
#pragma once
#include <torqueskin/model.h>

#include <string>
#include <vector>

#include "extension/extension_reader.h"
#include "lint/core_skin_checks.h"

namespace tsk::lint {

// The reader's result (the model, and which parts passed every rule) for one node.
struct ExtensionFinding : ExtensionRead {
  int64_t node = -1;
  std::string pointer;  // of the extension object
};

std::vector<ExtensionFinding> check_extension(const json& doc, const GltfData& data, const CoreFacts& facts, Collector& report);

}  // namespace tsk::lint
