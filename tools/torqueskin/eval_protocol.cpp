#include "eval_protocol.h"

#include <optional>

namespace tsk::cli {

EvalProtocol parse_eval_protocol(const EvalArgs& args, size_t examples) {
  EvalProtocol p;
  // K of kfold=K / extrapolate-angle=K.
  auto protocol_k = [&](const std::string& prefix) -> std::optional<size_t> {
    const std::string digits = args.protocol.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return std::nullopt;
    return static_cast<size_t>(std::stoul(digits));
  };
  if (!args.heldout.empty() && args.protocol != "in-sample") {
    p.error = "--heldout fits on every example and measures on " + args.heldout + "; it does not combine with --protocol " + args.protocol +
              " (drop one of the two)";
  } else if (!args.heldout.empty()) {
    p.protocol = StudyProtocol::HeldOut;
  } else if (args.protocol == "loo") {
    p.protocol = StudyProtocol::Folds;
    p.folds = examples;
    p.text = "leave-one-out";
  } else if (args.protocol.rfind("kfold=", 0) == 0) {
    p.protocol = StudyProtocol::Folds;
    const std::optional<size_t> k = protocol_k("kfold=");
    if (!k) p.error = "--protocol kfold=K needs a whole number K (got '" + args.protocol + "')";
    p.folds = k.value_or(0);
    p.text = args.protocol;
  } else if (args.protocol.rfind("extrapolate-angle=", 0) == 0) {
    p.protocol = StudyProtocol::ExtrapolateAngle;
    const std::optional<size_t> k = protocol_k("extrapolate-angle=");
    if (!k) p.error = "--protocol extrapolate-angle=K needs a whole number K of angles to hold out (got '" + args.protocol + "')";
    p.folds = k.value_or(0);
    p.text = args.protocol;
  } else if (args.protocol == "leave-one-angle-out") {
    p.protocol = StudyProtocol::LeaveOneAngleOut;
    p.text = args.protocol;
  } else if (args.protocol != "in-sample") {
    p.error = "--protocol must be in-sample, loo, kfold=K, extrapolate-angle=K or leave-one-angle-out (got '" + args.protocol + "')";
  }
  return p;
}

}  // namespace tsk::cli
