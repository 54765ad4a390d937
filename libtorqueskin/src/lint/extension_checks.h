// TSK_torque_skinning against its schema (schemas/node.TSK_torque_skinning.schema.json) and its
// consistency rules (schemas/README.md), on the raw JSON: placement and declaration, every property's
// type and range, every accessor's componentType/type/count derived from the rest of the data, every
// stored index in range, orderings, the weld, the incidence lists, and the factor's structure. What
// could be read is returned as a TorqueModel for the numeric checks.
#pragma once
#include <torqueskin/model.h>

#include <string>
#include <vector>

#include "lint/core_skin_checks.h"

namespace tsk::lint {

struct ExtensionFinding {
  int64_t node = -1;
  std::string pointer;  // of the extension object
  TorqueModel model;    // every array that could be read (float32 data as stored)
  // Parts that passed every check, so the numeric checks can rely on them without re-checking.
  bool surface_ok = false;     // weld, rest positions, triangles
  bool poisson_ok = false;     // free set, active set, areas, incidence
  bool factor_ok = false;      // size, permutation, compressed columns, positive pivots
  bool predictors_ok = false;  // rest frames, predictors, frames
};

std::vector<ExtensionFinding> check_extension(const json& doc, const GltfData& data, const CoreFacts& facts, Collector& report);

}  // namespace tsk::lint
