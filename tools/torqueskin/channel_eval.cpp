#include "channel_eval.h"

#include <torqueskin/eval.h>
#include <torqueskin/output_safety.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "eval_protocol.h"
#include "eval_summary.h"
#include "exit_status.h"
#include "formulation_option.h"
#include "log.h"

namespace tsk::cli {

namespace {

double gltf_mean(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map) {
  return mean_gltf_vertex_error(squared, weld_map, true);
}

// One channel's (or group's) study in the form the one-channel reports print.
EvalSummary cells_summary(const EvalArgs& args, const ExampleSet& set, const ChannelDegreeStudy& study, const ChannelDegreeCells& c) {
  // The channel's region only: the glTF vertices its triangles touch (ChannelDegreeCells::region).
  const std::vector<uint32_t> weld = region_weld_map(c, set.weld.weld_map);
  EvalSummary s;
  s.manifest = args.manifest;
  s.unit = args.unit;
  s.measured = study.example.size();
  s.length = set.limb_length();
  s.anova = analyse_two_way(args.manifest, "sq_error", degree_grid(c.cells, weld, args.unit == "vertex"), args.alpha);
  s.recommendation = recommend_degrees(s.anova.grid, s.anova.anova, args.alpha);
  for (const DegreeCell& cell : c.cells)
    s.methods.push_back(
        {"f_r deg " + std::to_string(cell.fr) + ", f_s deg " + std::to_string(cell.fs), cell.fr, cell.fs, gltf_mean(cell.squared, weld)});
  for (const MethodErrors& m : study.baselines) s.methods.push_back({m.method, 0, 0, gltf_mean(m.squared, weld)});
  return s;
}

std::string channel_list(const ExampleSet& set, const std::vector<size_t>& channels) {
  std::string out;
  for (size_t k : channels) out += (out.empty() ? "'" : ", '") + set.channels[k].name + "'";
  return out;
}

nlohmann::ordered_json cells_json(const ExampleSet& set, const ChannelDegreeCells& c, const EvalSummary& s) {
  nlohmann::ordered_json j;
  j["name"] = c.name;
  std::vector<std::string> names;
  for (size_t k : c.channels) names.push_back(set.channels[k].name);
  j["channels"] = names;
  j["triangles"] = c.triangles;
  j["vertices_measured"] = c.region.size();
  j["vertices"] = set.weld.weld_map.size();
  j["anova"] = nlohmann::ordered_json::parse(json_report(s.anova));
  j["methods"] = method_rows_json(s);
  const DegreeRecommendation& r = s.recommendation;
  const nlohmann::ordered_json p = scheffe_json(r);
  j["recommendation"] = {{"fr_degree", r.fr},           {"fs_degree", r.fs}, {"best_fr_degree", r.best_fr},
                         {"best_fs_degree", r.best_fs}, {"alpha", r.alpha},  {"scheffe", p}};
  return j;
}

}  // namespace

// Several torque channels: the comparison and each channel's separability on the fit on every example
// (measured in-sample or on --heldout), then the degree study per channel and group under --protocol.
int run_channel_eval(const GlobalArgs& global, const EvalArgs& args, const ExampleSet& set, const FitOptions& opt) {
  if (!args.report_dir.empty() || args.paired)
    return report_error("eval: " + set.manifest.path + " has " + std::to_string(set.channels.size()) +
                            " torque channels; --report and --paired take one channel (run eval without them; --csv and --format json "
                            "carry every channel's cells)",
                        2);
  const EvalProtocol parsed = parse_eval_protocol(args, set.examples.size());
  if (!parsed.error.empty()) return report_error(parsed.error, 2);
  if (parsed.protocol == StudyProtocol::ExtrapolateAngle || parsed.protocol == StudyProtocol::LeaveOneAngleOut)
    return report_error("eval: " + set.manifest.path + ": --protocol " + args.protocol + " holds out the angles of one torque joint, but " +
                            std::to_string(set.channels.size()) +
                            " torque channels have several; use --protocol in-sample, loo or kfold=K, or --heldout",
                        2);
  ExampleSet held;
  std::string protocol_text = parsed.text;
  if (parsed.protocol == StudyProtocol::HeldOut) {
    held = load_example_set(args.heldout, false);
    for (const auto& w : held.warnings) warn(w);
  }
  if (!args.csv.empty()) check_output_against_inputs(args.csv);  // before the study, not after it
  const ExampleSet* heldout = parsed.protocol == StudyProtocol::HeldOut ? &held : nullptr;
  const ChannelStudy c = run_channel_study(set, heldout, opt);
  const ChannelDegreeStudy study = run_channel_degree_study(set, heldout, parsed.protocol, parsed.folds, opt);
  if (heldout) protocol_text = "held-out (" + std::to_string(c.test_examples) + " examples of " + args.heldout + ")";
  if (!study.skipped.empty()) {
    protocol_text += " (" + std::to_string(study.skipped.size()) + " of " + std::to_string(study.folds) + " folds skipped:";
    for (const auto& k : study.skipped) protocol_text += " fold " + std::to_string(k.fold) + ": " + k.reason + ";";
    protocol_text.back() = ')';
    for (const auto& k : study.skipped) warn("fold " + std::to_string(k.fold) + " skipped: " + k.reason);
  }
  std::vector<EvalSummary> channels, groups;
  for (const ChannelDegreeCells& cells : study.channels) channels.push_back(cells_summary(args, set, study, cells));
  for (const ChannelDegreeCells& cells : study.groups) groups.push_back(cells_summary(args, set, study, cells));
  if (!args.csv.empty()) write_channel_degree_csv(args.csv, study, set.weld.weld_map);
  const std::string fitted = "f_r deg " + std::to_string(opt.fr_degree) + ", f_s deg " + std::to_string(opt.fs_degree);
  const std::string measured =
      heldout ? "held-out (" + std::to_string(c.test_examples) + " examples of " + args.heldout + ")" : "in-sample";

  if (args.format == "json") {
    nlohmann::ordered_json j;
    j["manifest"] = set.manifest.path;
    j["protocol"] = measured;
    j["formulation"] = formulation_name(opt.formulation);
    j["training_examples"] = c.training_examples;
    j["test_examples"] = c.test_examples;
    j["active_triangles"] = c.active_triangles;
    j["mse"] = {{"lbs", c.lbs_mse}, {"torque_model", c.model_mse}, {"pose_space_correctives", c.correctives_mse}};
    j["mse_over_lbs"] = {{"torque_model", c.model_mse / c.lbs_mse}, {"pose_space_correctives", c.correctives_mse / c.lbs_mse}};
    nlohmann::ordered_json sep = nlohmann::ordered_json::array();
    for (const ChannelSeparation& s : c.separation)
      sep.push_back({{"channel", s.name},
                     {"triangles", s.triangles},
                     {"peak", s.peak},
                     {"outside", s.outside},
                     {"outside_over_peak", s.peak > 0 ? s.outside / s.peak : 0.0}});
    j["separation"] = sep;
    nlohmann::ordered_json d;
    d["protocol"] = protocol_text;
    d["unit"] = args.unit;
    d["examples_measured"] = study.example.size();
    d["folds"] = study.folds;
    nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
    for (const auto& k : study.skipped) skipped.push_back({{"fold", k.fold}, {"reason", k.reason}});
    d["skipped_folds"] = skipped;
    d["fitted_degrees"] = {{"fr_degree", opt.fr_degree}, {"fs_degree", opt.fs_degree}};
    d["length"] = set.limb_length();
    d["rule"] = recommendation_rule(args.alpha);
    d["channels"] = nlohmann::ordered_json::array();
    for (size_t k = 0; k < channels.size(); ++k) d["channels"].push_back(cells_json(set, study.channels[k], channels[k]));
    d["groups"] = nlohmann::ordered_json::array();
    for (size_t g = 0; g < groups.size(); ++g) d["groups"].push_back(cells_json(set, study.groups[g], groups[g]));
    j["degree_study"] = d;
    if (!args.csv.empty()) j["csv"] = args.csv;
    std::printf("%s\n", j.dump(2).c_str());
    return finish_stdout(0);
  }
  std::string out = set.manifest.path + ": " + std::to_string(set.channels.size()) + " torque channels, " +
                    std::to_string(c.training_examples) + " training examples, measured " + measured + ", formulation " +
                    formulation_name(opt.formulation) + "\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "MSE per welded vertex (relative to LBS): torque model %.4g (%.4f), pose-space correctives %.4g (%.4f), LBS %.4g\n",
                c.model_mse, c.model_mse / c.lbs_mse, c.correctives_mse, c.correctives_mse / c.lbs_mse, c.lbs_mse);
  out += line;
  out += "each channel alone at its maximum against all at their minimum (largest displacement over the test poses):\n";
  for (const ChannelSeparation& s : c.separation) {
    std::snprintf(line, sizeof line, "  %-16s %5zu of %zu triangles  peak %.4g  outside its triangles %.4g (%.3f%% of the peak)\n",
                  s.name.c_str(), s.triangles, c.active_triangles, s.peak, s.outside, s.peak > 0 ? 100.0 * s.outside / s.peak : 0.0);
    out += line;
  }
  out += "\nDegree study per channel: protocol " + protocol_text + "; " + std::to_string(study.example.size()) +
         " examples measured; unit " + args.unit + "; each channel's nine (deg f_r, deg f_s) cells with every other channel at " + fitted +
         " (the fitted degrees), measured on the vertices its triangles touch\n";
  const std::string of_vertices = " of " + std::to_string(set.weld.weld_map.size()) + " vertices: ";
  auto on = [&](const ChannelDegreeCells& c, const std::string& whose) {
    return "on " + std::to_string(c.region.size()) + of_vertices + (c.triangles ? whose : "it moves no triangle, so every vertex");
  };
  auto section = [&](const std::string& title, const EvalSummary& s) {
    out += "\n== " + title + " ==\n\n" + text_report(s.anova) + "\n" + method_table_text(s) + "\n" + recommendation_text(s);
  };
  for (size_t k = 0; k < channels.size(); ++k)
    section("channel '" + study.channels[k].name + "' (" + std::to_string(study.channels[k].triangles) + " of " +
                std::to_string(study.active_triangles) + " active triangles" +
                (study.channels[k].triangles ? "" : ": its polynomials move nothing, so its nine cells are equal") + "; " +
                on(study.channels[k], "channel " + study.channels[k].name + "'s region") + ")",
            channels[k]);
  for (size_t g = 0; g < groups.size(); ++g)
    section("channels " + channel_list(set, study.groups[g].channels) + " together (they share triangles; " +
                std::to_string(study.groups[g].triangles) + " of " + std::to_string(study.active_triangles) +
                " active triangles): the nine cells applied to all of them at once, " + on(study.groups[g], "their regions' union"),
            groups[g]);
  out += "\nPer channel (" + protocol_text + "):";
  for (size_t k = 0; k < channels.size(); ++k)
    out += std::string(k ? ";" : "") + " " + study.channels[k].name + " f_r " + std::to_string(channels[k].recommendation.fr) + ", f_s " +
           std::to_string(channels[k].recommendation.fs);
  out += ". `fit --fr-degree auto --fs-degree auto` picks each channel's degrees by this rule in-sample.\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
  if (global.verbose && !args.csv.empty()) log_line(global, "wrote " + args.csv);
  return finish_stdout(0);
}

}  // namespace tsk::cli
