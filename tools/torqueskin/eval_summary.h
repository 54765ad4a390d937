// What `eval` measured, in the form its text, JSON and Markdown outputs print.
#pragma once
#include <string>
#include <vector>

#include <torqueskin/eval.h>
#include <torqueskin/examples.h>

#include <nlohmann/json.hpp>

#include "stats_report.h"

namespace tsk::cli {

struct MethodRow {
  std::string method;
  int fr = 0, fs = 0;  // the cell's degrees; 0 for a baseline
  double mse = 0.0;    // mean over measured examples and glTF vertices
};

struct EvalSummary {
  std::string manifest, protocol, unit;
  size_t measured = 0;  // examples measured (rows per cell)
  double length = 1.0;  // the rest bounding-box diagonal
  StatsReport anova;
  std::vector<MethodRow> methods;  // the nine cells, then the baselines (LBS last)
  DegreeRecommendation recommendation;
  double lbs_mse() const { return methods.back().mse; }
};

// Every line of the comparison table and the recommendation as text (shared by text and Markdown).
std::string method_table_text(const EvalSummary& s);
std::string recommendation_text(const EvalSummary& s);
// The same for `--format json` (one- and several-channel eval): the method rows, and the Scheffé p of
// each of the nine cells against the best.
nlohmann::ordered_json method_rows_json(const EvalSummary& s);
nlohmann::ordered_json scheffe_json(const DegreeRecommendation& r);
// `eval --paired`: the paired t-tests against the best cell; `unit` is the ANOVA unit they pair on.
std::string paired_text(const PairedComparisons& paired, const std::string& unit);

// Refuses (tsk::FileError) a report whose files (report.md, render_job.json and the images
// torqueskin-preview will write) include one of eval's inputs, or two of which (with `csv`, when
// given) are one file. Call before the study.
void check_eval_report_outputs(const std::string& dir, const std::string& csv);

// Refuses (tsk::Error naming the output, the row and column or vertex) a report that would carry a
// number that is not finite: the method table, the heat maps, the blend plot. Call before writing
// any output.
void check_eval_report_numbers(const std::string& dir, const EvalSummary& s, const DegreeStudy& study, const ExampleSet& set,
                               const ExampleSet& measured_set);

// The Markdown report with images rendered by torqueskin-preview (see eval_report.cpp); `paired_section`
// is the text of `--paired` (empty: none). Returns
// warnings (e.g. images skipped because torqueskin-preview is not built). Throws tsk::Error when
// the folder cannot be written or a number is not finite (the checks above, again).
std::vector<std::string> write_eval_report(const std::string& dir, const EvalSummary& s, const DegreeStudy& study, const ExampleSet& set,
                                           const ExampleSet& measured_set, const std::string& command_line,
                                           const std::string& paired_section = "");

}  // namespace tsk::cli
