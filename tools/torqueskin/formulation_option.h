// --formulation for fit and eval: a named formulation as it is, "auto" chosen by leave-one-angle-out
// cross-validation on the set's examples (the library's choose_formulation), with the choice and
// the cross-validation errors logged.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>

#include <string>

#include "commands.h"

namespace tsk::cli {

Formulation resolve_formulation(const GlobalArgs& global, const ExampleSet& set, const FitOptions& options, const std::string& value);

}  // namespace tsk::cli
