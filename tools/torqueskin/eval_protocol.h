// `eval --protocol` / `--heldout` as the study takes them, shared by the one-channel and the
// several-channel evaluation.
#pragma once
#include <torqueskin/eval.h>

#include <string>

#include "commands.h"

namespace tsk::cli {

struct EvalProtocol {
  StudyProtocol protocol = StudyProtocol::InSample;
  size_t folds = 0;                // K of kfold=K / extrapolate-angle=K; #examples for loo
  std::string text = "in-sample";  // as the report's protocol line starts
  std::string error;               // non-empty: the usage error to report (exit 2)
};

// `examples` is the training manifest's example count (loo's K). A held-out manifest's count is
// added to `text` by the caller (it is loaded later).
EvalProtocol parse_eval_protocol(const EvalArgs& args, size_t examples);

}  // namespace tsk::cli
