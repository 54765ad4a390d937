// `torqueskin eval MANIFEST [--protocol in-sample|loo|kfold=K|extrapolate-angle=K|leave-one-angle-out]
// [--heldout H] [--unit ...] [--csv F] [--format text|json] [--report DIR] [--paired]`: the paper's experiment — nine (deg f_r, deg f_s) cells, two-way
// ANOVA with Scheffé tests — beside the baselines on the same examples, and a choice of degrees.
#include <torqueskin/eval.h>
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/output_safety.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "exit_status.h"
#include "channel_eval.h"
#include "eval_protocol.h"
#include "eval_summary.h"
#include "formulation_option.h"
#include "log.h"

namespace tsk::cli {

namespace {

double gltf_mean(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map) {
  const std::vector<double> v = gltf_vertex_errors(squared, weld_map, true);
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

std::string degree_list(const std::vector<double>& radians) {
  std::string out;
  for (double a : radians) out += (out.empty() ? "" : ", ") + format("%.4g", a * 180.0 / 3.14159265358979323846);
  return out + " deg";
}

// What the angle protocols held out, for the protocol line.
std::string angle_plan_text(StudyProtocol protocol, const DegreeStudy& study) {
  if (protocol == StudyProtocol::ExtrapolateAngle) {
    const StudyFold& f = study.plan.front();
    return " (trained on " + std::to_string(f.train.size()) + " examples at torque-joint angles " + degree_list(f.train_angles) +
           "; measured on " + std::to_string(f.test.size()) + " at " + degree_list(f.test_angles) + ")";
  }
  std::vector<double> angles;
  for (const StudyFold& f : study.plan) angles.insert(angles.end(), f.test_angles.begin(), f.test_angles.end());
  return " (" + std::to_string(study.plan.size()) + " folds, each holding out one torque-joint angle: " + degree_list(angles) + ")";
}

nlohmann::ordered_json fold_plan_json(const DegreeStudy& study) {
  nlohmann::ordered_json folds = nlohmann::ordered_json::array();
  auto degrees = [](const std::vector<double>& radians) {
    std::vector<double> out;
    for (double a : radians) out.push_back(a * 180.0 / 3.14159265358979323846);
    return out;
  };
  for (size_t f = 0; f < study.plan.size(); ++f) {
    const StudyFold& fold = study.plan[f];
    bool skipped = false;
    for (const auto& k : study.skipped) skipped = skipped || k.fold == f;
    nlohmann::ordered_json j{{"fold", f}, {"train_examples", fold.train.size()}, {"test_examples", fold.test.size()}};
    if (!fold.test_angles.empty()) j["train_angles_deg"] = degrees(fold.train_angles), j["test_angles_deg"] = degrees(fold.test_angles);
    j["skipped"] = skipped;
    folds.push_back(j);
  }
  return folds;
}

nlohmann::ordered_json paired_json(const PairedComparisons& paired) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const PairedMethodTest& r : paired.rows) {
    nlohmann::ordered_json row{{"method", r.method}};
    if (r.fr) row["fr_degree"] = r.fr, row["fs_degree"] = r.fs;
    row["n"] = r.test.n;
    row["mean_diff"] = r.test.mean_diff;
    row["sd_diff"] = r.test.sd_diff;
    row["t"] = r.test.t;
    row["df"] = r.test.df;
    row["p"] = r.test.p;
    row["p_holm"] = r.p_holm;
    rows.push_back(row);
  }
  return {{"reference", {{"fr_degree", paired.best_fr}, {"fs_degree", paired.best_fs}}},
          {"test", "paired t-test of method - reference per ANOVA unit, two-sided; p_holm: Holm-adjusted over the rows"},
          {"comparisons", rows}};
}

std::string json_output(const EvalSummary& s, const DegreeStudy& study, const std::string& csv, const PairedComparisons* paired) {
  nlohmann::ordered_json j;
  j["manifest"] = s.manifest;
  j["protocol"] = s.protocol;
  j["unit"] = s.unit;
  j["examples_measured"] = s.measured;
  j["folds"] = study.folds;
  nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
  for (const auto& k : study.skipped) skipped.push_back({{"fold", k.fold}, {"reason", k.reason}});
  j["skipped_folds"] = skipped;
  j["fold_plan"] = fold_plan_json(study);
  j["length"] = s.length;
  j["anova"] = nlohmann::ordered_json::parse(json_report(s.anova));
  j["methods"] = method_rows_json(s);
  const DegreeRecommendation& r = s.recommendation;
  const nlohmann::ordered_json p = scheffe_json(r);
  j["recommendation"] = {{"fr_degree", r.fr},
                         {"fs_degree", r.fs},
                         {"best_fr_degree", r.best_fr},
                         {"best_fs_degree", r.best_fs},
                         {"alpha", r.alpha},
                         {"rule", recommendation_rule(r.alpha)},
                         {"scheffe", p}};
  if (paired) j["paired"] = paired_json(*paired);
  if (!csv.empty()) j["csv"] = csv;
  return j.dump(2) + "\n";
}

}  // namespace

int run_eval(const GlobalArgs& global, const EvalArgs& args) {
  try {
    const ExampleSet set = load_example_set(args.manifest);
    for (const auto& w : set.warnings) warn(w);
    FitOptions opt;
    opt.fr_degree = args.fit.fr_degree == "auto" ? 2 : std::stoi(args.fit.fr_degree);
    opt.fs_degree = args.fit.fs_degree == "auto" ? 2 : std::stoi(args.fit.fs_degree);
    opt.anchor_threshold = args.fit.anchor_threshold;
    opt.free_rings = args.fit.free_rings;
    opt.ridge = args.fit.ridge;
    opt.threads = args.fit.threads;
    opt.formulation = resolve_formulation(global, set, opt, args.fit.formulation);
    if (set.several_channels()) return run_channel_eval(global, args, set, opt);

    const EvalProtocol parsed = parse_eval_protocol(args, set.examples.size());
    if (!parsed.error.empty()) return report_error(parsed.error, 2);
    const StudyProtocol protocol = parsed.protocol;
    const size_t folds = parsed.folds;
    std::string protocol_text = parsed.text;
    ExampleSet held;
    if (protocol == StudyProtocol::HeldOut) {
      held = load_example_set(args.heldout, false);
      for (const auto& w : held.warnings) warn(w);
      protocol_text = "held-out (" + std::to_string(held.examples.size()) + " examples of " + args.heldout + ")";
    }

    if (!args.csv.empty()) check_output_against_inputs(args.csv);  // before the study, not after it
    if (!args.report_dir.empty()) check_eval_report_outputs(args.report_dir, args.csv);
    const DegreeStudy study = run_degree_study(set, protocol == StudyProtocol::HeldOut ? &held : nullptr, protocol, folds, opt);
    const ExampleSet& measured_set = protocol == StudyProtocol::HeldOut ? held : set;
    if (protocol == StudyProtocol::ExtrapolateAngle || protocol == StudyProtocol::LeaveOneAngleOut)
      protocol_text += angle_plan_text(protocol, study);
    if (!study.skipped.empty()) {
      protocol_text += " (" + std::to_string(study.skipped.size()) + " of " + std::to_string(study.folds) + " folds skipped:";
      for (const auto& k : study.skipped) protocol_text += " fold " + std::to_string(k.fold) + ": " + k.reason + ";";
      protocol_text.back() = ')';
      for (const auto& k : study.skipped) warn("fold " + std::to_string(k.fold) + " skipped: " + k.reason);
    }
    const std::vector<uint32_t>& weld = set.weld.weld_map;
    const bool per_vertex = args.unit == "vertex";

    EvalSummary s;
    s.manifest = args.manifest;
    s.protocol = protocol_text;
    s.unit = args.unit;
    s.measured = study.example.size();
    s.length = set.limb_length();
    s.anova = analyse_two_way(args.manifest, "sq_error", degree_grid(study, weld, per_vertex), args.alpha);
    s.recommendation = recommend_degrees(s.anova.grid, s.anova.anova, args.alpha);
    for (const DegreeCell& c : study.cells)
      s.methods.push_back(
          {"f_r deg " + std::to_string(c.fr) + ", f_s deg " + std::to_string(c.fs), c.fr, c.fs, gltf_mean(c.squared, weld)});
    for (const MethodErrors& m : study.baselines) s.methods.push_back({m.method, 0, 0, gltf_mean(m.squared, weld)});

    std::optional<PairedComparisons> paired;
    if (args.paired) paired = paired_against_best(study, weld, per_vertex);
    // Every number of every output checked before the first is written: a refusal writes nothing.
    if (!args.report_dir.empty()) check_eval_report_numbers(args.report_dir, s, study, set, measured_set);
    if (!args.csv.empty()) write_degree_csv(args.csv, study, weld);
    if (!args.report_dir.empty()) {
      std::string cmd = "torqueskin eval " + args.manifest;
      if (!args.heldout.empty())
        cmd += " --heldout " + args.heldout;
      else
        cmd += " --protocol " + args.protocol;
      cmd += " --unit " + args.unit + (args.paired ? " --paired" : "") + " --report " + args.report_dir;
      const std::string paired_section = paired ? paired_text(*paired, args.unit) : "";
      for (const auto& w : write_eval_report(args.report_dir, s, study, set, measured_set, cmd, paired_section)) warn(w);
    }

    std::string out;
    if (args.format == "json") {
      out = json_output(s, study, args.csv, paired ? &*paired : nullptr);
    } else {
      out = args.manifest + ": protocol " + protocol_text + "; " + std::to_string(s.measured) + " examples measured; unit " + args.unit +
            (per_vertex ? " (each glTF vertex's squared error averaged over the measured examples)"
                        : " (every glTF vertex of every measured example)") +
            "\n\n" + text_report(s.anova) + "\n" + method_table_text(s) + "\n" + recommendation_text(s) +
            (paired ? "\n" + paired_text(*paired, args.unit) : "");
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    if (global.verbose && !args.csv.empty()) log_line(global, "wrote " + args.csv);
    return finish_stdout(0);
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
