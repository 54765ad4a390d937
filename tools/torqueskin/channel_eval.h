// `eval` of a several-channel manifest (docs/eval.md "Several torque channels"): the model beside
// pose-space correctives and LBS, each channel's separability, and the degree study per channel and
// per group of channels sharing triangles.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>

#include "commands.h"

namespace tsk::cli {

int run_channel_eval(const GlobalArgs& global, const EvalArgs& args, const ExampleSet& set, const FitOptions& opt);

}  // namespace tsk::cli
