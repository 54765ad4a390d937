// `torqueskin eval MANIFEST [--heldout H] [--protocol ...]`: what the torque model buys over the
// alternatives, measured on examples kept out of the fit (or in-sample, the paper's protocol).
#include <torqueskin/fit.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "eval/method_comparison.h"
#include "fit/example_set.h"
#include "log.h"

namespace tsk::cli {

int run_eval(const GlobalArgs& global, const EvalArgs& args) {
  try {
    const ExampleSet set = load_example_set(args.manifest);
    for (const auto& w : set.warnings) warn(w);
    FitOptions opt;
    opt.fr_degree = std::stoi(args.fit.fr_degree);
    opt.fs_degree = std::stoi(args.fit.fs_degree);
    opt.anchor_threshold = args.fit.anchor_threshold;
    opt.ridge = args.fit.ridge;
    opt.threads = args.fit.threads;
    std::vector<size_t> all(set.examples.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;

    std::vector<MethodErrors> methods;
    std::string protocol;
    if (!args.heldout.empty()) {
      const ExampleSet held = load_example_set(args.heldout, false);
      std::vector<size_t> test(held.examples.size());
      for (size_t i = 0; i < test.size(); ++i) test[i] = i;
      methods = compare_methods(set, all, held, test, opt);
      protocol = "held-out (" + std::to_string(test.size()) + " examples from " + args.heldout + ")";
    } else if (args.protocol == "in-sample") {
      methods = compare_methods(set, all, set, all, opt);
      protocol = "in-sample";
    } else {
      // k-fold over the examples that are not at the torque extremes' only support: fold f holds out
      // every K-th example; a fold that would remove all min- or max-torque examples is skipped.
      size_t k = set.examples.size();
      if (args.protocol.rfind("kfold=", 0) == 0) k = std::stoul(args.protocol.substr(6));
      else if (args.protocol != "loo") return report_error("--protocol must be in-sample, loo or kfold=K", 2);
      if (k < 2) return report_error("--protocol kfold=K needs K >= 2", 2);
      size_t skipped = 0;
      for (size_t f = 0; f < k; ++f) {
        std::vector<size_t> train, test;
        for (size_t i : all) (i % k == f ? test : train).push_back(i);
        if (test.empty()) continue;
        std::vector<MethodErrors> fold;
        try {
          fold = compare_methods(set, train, set, test, opt);
        } catch (const Error&) {
          ++skipped;  // this fold leaves no example at one of the torque extremes
          continue;
        }
        if (methods.empty()) methods = fold;
        else
          for (size_t m = 0; m < fold.size(); ++m)
            methods[m].squared.insert(methods[m].squared.end(), fold[m].squared.begin(), fold[m].squared.end());
      }
      if (methods.empty()) return report_error(args.manifest + ": no fold could be fitted (every fold removes all examples at a torque extreme)");
      protocol = args.protocol + (skipped ? " (" + std::to_string(skipped) + " folds skipped: they held out every example at a torque extreme)" : "");
    }
    const double length = set.limb_length();
    const double lbs = methods.back().mean();
    if (args.format == "json") {
      nlohmann::ordered_json j;
      j["manifest"] = args.manifest;
      j["protocol"] = protocol;
      j["length"] = length;
      j["methods"] = nlohmann::ordered_json::array();
      for (const auto& m : methods)
        j["methods"].push_back({{"method", m.method}, {"mse", m.mean()}, {"ratio_to_lbs", m.mean() / lbs}, {"rms_over_length", std::sqrt(m.mean()) / length}});
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s, protocol %s; length scale (rest bounding-box diagonal) %.4f\n", args.manifest.c_str(), protocol.c_str(), length);
      std::printf("%-24s %14s %10s %12s\n", "method", "MSE", "MSE/LBS", "RMS/length");
      for (const auto& m : methods)
        std::printf("%-24s %14.6e %10.4f %11.4f%%\n", m.method.c_str(), m.mean(), m.mean() / lbs, 100.0 * std::sqrt(m.mean()) / length);
    }
    (void)global;
    return 0;
  } catch (const Error& e) {
    return report_error(e.what());
  }
}

}  // namespace tsk::cli
