// `eval --report DIR`: a self-contained Markdown report (tables, heat maps of the best and worst
// cells, the fitted f_r and f_s against the per-example weights). The images are drawn by
// torqueskin-preview from a job file, so this executable never loads OpenImageIO.
#include <torqueskin/eval.h>
#include <torqueskin/examples.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "eval_summary.h"
#include "preview_launcher.h"

namespace tsk::cli {

namespace fs = std::filesystem;

namespace {

// The files a report writes in its folder; the images are torqueskin-preview's (a child process that
// knows nothing of eval's inputs), so eval checks their paths itself.
constexpr const char* kReportFile = "report.md";
constexpr const char* kJobFile = "render_job.json";
constexpr const char* kBestImage = "errors_best.png";
constexpr const char* kWorstImage = "errors_worst.png";
constexpr const char* kBlendImage = "blend.png";

std::string in_dir(const std::string& dir, const char* name) { return (fs::path(dir) / name).string(); }

// The heat map of one cell: its per-vertex mean error on the measured example where LBS is worst.
nlohmann::ordered_json heatmap_job(const std::string& output, const std::string& title, const std::vector<double>& values, double hi,
                                   const ExampleSet& set, const Example& shown) {
  nlohmann::ordered_json j;
  j["output"] = output;
  j["title"] = title;
  std::vector<float> pos;
  for (uint32_t w : set.weld.weld_map)
    for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(shown.shape[w][c]));
  std::vector<uint32_t> tri;
  for (const auto& t : set.rig.triangles) tri.insert(tri.end(), t.begin(), t.end());
  j["positions"] = pos;
  j["triangles"] = tri;
  j["values"] = values;
  j["range"] = {0.0, hi};
  j["value_label"] = "mean sq. err. m^2";
  return j;
}

nlohmann::ordered_json blend_panel(const std::string& title, const std::string& y_label, const std::vector<double>& t,
                                   const std::vector<double>& w) {
  nlohmann::ordered_json p;
  p["title"] = title;
  p["x_label"] = "normalised torque";
  p["y_label"] = y_label;
  nlohmann::ordered_json pts = nlohmann::ordered_json::array();
  for (size_t i = 0; i < t.size(); ++i) pts.push_back({t[i], w[i]});
  p["points"] = pts;
  p["curves"] = nlohmann::ordered_json::array();
  for (int d = 1; d <= 3; ++d)
    p["curves"].push_back({{"label", "degree " + std::to_string(d)}, {"coefficients", fit_blend_polynomial(t, w, d)}});
  return p;
}

// What the report draws and prints, built before any file is written so that every number can be
// checked first.
struct ReportContent {
  nlohmann::ordered_json job;
  size_t shown = 0;  // the measured example the heat maps are drawn on
};

ReportContent build_report_content(const std::string& dir, const DegreeStudy& study, const ExampleSet& set,
                                   const ExampleSet& measured_set) {
  ReportContent content;
  // Best and worst cells by mean; the example shown is the measured one where LBS errs most.
  size_t best = 0, worst = 0;
  for (size_t c = 1; c < study.cells.size(); ++c) {
    if (study.cells[c].mean() < study.cells[best].mean()) best = c;
    if (study.cells[c].mean() > study.cells[worst].mean()) worst = c;
  }
  const std::vector<double> vb = gltf_vertex_errors(study.cells[best].squared, set.weld.weld_map, true);
  const std::vector<double> vw = gltf_vertex_errors(study.cells[worst].squared, set.weld.weld_map, true);
  const double hi = std::max(*std::max_element(vb.begin(), vb.end()), *std::max_element(vw.begin(), vw.end()));
  double shown_err = -1.0;
  for (size_t i : study.example) {
    const Example& e = measured_set.examples[i];
    double err = 0.0;
    for (size_t v = 0; v < e.shape.size(); ++v) err += (e.lbs[v] - e.shape[v]).squaredNorm();
    if (err > shown_err) shown_err = err, content.shown = i;
  }
  auto cell_name = [&](size_t c) {
    return "f_r deg " + std::to_string(study.cells[c].fr) + ", f_s deg " + std::to_string(study.cells[c].fs);
  };
  const Example& shown = measured_set.examples[content.shown];
  content.job["heatmaps"] = {heatmap_job(in_dir(dir, kBestImage), "best: " + cell_name(best), vb, hi, set, shown),
                             heatmap_job(in_dir(dir, kWorstImage), "worst: " + cell_name(worst), vw, hi, set, shown)};
  const FitReport& fr = study.first_report;
  nlohmann::ordered_json plot;
  plot["output"] = in_dir(dir, kBlendImage);
  plot["panels"] = {blend_panel("f_r (rotation)", "w_r", fr.tau_hat, fr.w_r), blend_panel("f_s (scale/shear)", "w_s", fr.tau_hat, fr.w_s)};
  content.job["plots"] = {plot};
  return content;
}

// The first number of `values` that is not finite, as an error naming `output` and `where(i)`.
template <typename Where>
void check_finite(const std::string& output, const std::vector<double>& values, Where where) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw Error(non_finite_output_message(output, where(i), values[i],
                                            "the study gave no finite value there; check the manifest's examples with `torqueskin "
                                            "inspect` and run `torqueskin eval` without --report to see the table"));
}

void check_content_numbers(const std::string& dir, const EvalSummary& s, const ReportContent& content) {
  // The tables of report.md: every method row's MSE, MSE/LBS and RMS/length.
  const std::string md = in_dir(dir, kReportFile);
  for (const MethodRow& m : s.methods) {
    const std::vector<double> row{m.mse, m.mse / s.lbs_mse(), std::sqrt(m.mse) / s.length};
    const char* columns[] = {"MSE", "MSE/LBS", "RMS/length"};
    check_finite(md, row, [&](size_t c) { return "the method table, row '" + m.method + "', column " + columns[c]; });
  }
  // The heat maps: each vertex's position and value, and the colour scale.
  for (const auto& h : content.job["heatmaps"]) {
    const std::string image = h["output"].get<std::string>();
    check_finite(image, h["positions"].get<std::vector<double>>(),
                 [](size_t i) { return "vertex " + std::to_string(i / 3) + "'s position, coordinate " + std::to_string(i % 3); });
    check_finite(image, h["values"].get<std::vector<double>>(), [](size_t v) { return "vertex " + std::to_string(v) + "'s error"; });
    check_finite(image, h["range"].get<std::vector<double>>(), [](size_t) { return std::string("the colour scale's range"); });
  }
  // The blend plot: each example's point and each curve's coefficients.
  for (const auto& p : content.job["plots"]) {
    const std::string image = p["output"].get<std::string>();
    for (const auto& panel : p["panels"]) {
      const std::string title = panel["title"].get<std::string>();
      const auto& points = panel["points"];
      for (size_t i = 0; i < points.size(); ++i)
        check_finite(image, points[i].get<std::vector<double>>(), [&](size_t c) {
          return "panel '" + title + "', example " + std::to_string(i) + ", column " + (c == 0 ? "normalised torque" : "weight");
        });
      for (const auto& curve : panel["curves"])
        check_finite(image, curve["coefficients"].get<std::vector<double>>(), [&](size_t k) {
          return "panel '" + title + "', curve '" + curve["label"].get<std::string>() + "', coefficient " + std::to_string(k);
        });
    }
  }
}

}  // namespace

void check_eval_report_outputs(const std::string& dir, const std::string& csv) {
  std::vector<std::string> outputs;
  for (const char* name : {kReportFile, kJobFile, kBestImage, kWorstImage, kBlendImage}) {
    outputs.push_back(in_dir(dir, name));
    check_output_against_inputs(outputs.back());
  }
  if (!csv.empty()) outputs.push_back(csv);
  check_distinct_outputs(outputs);
}

void check_eval_report_numbers(const std::string& dir, const EvalSummary& s, const DegreeStudy& study, const ExampleSet& set,
                               const ExampleSet& measured_set) {
  check_content_numbers(dir, s, build_report_content(dir, study, set, measured_set));
}

std::vector<std::string> write_eval_report(const std::string& dir, const EvalSummary& s, const DegreeStudy& study, const ExampleSet& set,
                                           const ExampleSet& measured_set, const std::string& command_line,
                                           const std::string& paired_section) {
  const ReportContent content = build_report_content(dir, study, set, measured_set);
  check_content_numbers(dir, s, content);  // before the folder or any file is made
  std::vector<std::string> warnings;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir + ": cannot create the report folder (" + ec.message() + "); give a folder path you can write to");
  check_eval_report_outputs(dir, "");  // again now that the folder exists: the child writes the images unchecked
  const fs::path job_path = in_dir(dir, kJobFile);
  write_output_file(job_path.string(), content.job.dump());
  bool images = false;
  const int rc = run_preview_child({"--job", job_path.string(), "-q"});
  if (rc == 0) {
    images = true;
    fs::remove(job_path, ec);
  } else if (rc < 0) {
    warnings.push_back("--report: torqueskin-preview is not built (TSK_BUILD_RENDER), so the report has no images; the job is in " +
                       job_path.string());
  } else {
    warnings.push_back("--report: torqueskin-preview failed (exit " + std::to_string(rc) + "); the report has no images; the job is in " +
                       job_path.string());
  }

  const size_t shown = content.shown;
  const Example& ex = measured_set.examples[shown];
  std::string md = "# torqueskin eval: " + s.manifest + "\n\n";
  md += "Command:\n\n```sh\n" + command_line + "\n```\n\n";
  md += "Protocol " + s.protocol + "; " + std::to_string(s.measured) + " examples measured; ANOVA unit `" + s.unit + "`.\n\n";
  md += "## Nine cells: two-way ANOVA of the squared vertex error\n\n```text\n" + text_report(s.anova) + "```\n\n";
  md += "## Against the baselines\n\n```text\n" + method_table_text(s) + "```\n\n";
  md += "## Recommendation\n\n```text\n" + recommendation_text(s) + "```\n\n";
  if (!paired_section.empty()) md += "## Paired per-vertex tests\n\n```text\n" + paired_section + "```\n\n";
  if (images) {
    md +=
        "## Error heat maps\n\nPer-vertex squared error averaged over the measured examples, drawn on the measured example where LBS errs "
        "most "
        "(manifest index " +
        std::to_string(shown) + ", torque " + format("%g", ex.torque) + "); one colour scale for both.\n\n";
    md += "| best cell | worst cell |\n|---|---|\n| ![best](errors_best.png) | ![worst](errors_worst.png) |\n\n";
    md += "## Blend functions\n\nThe per-example weights w_r, w_s of the " + std::string(study.folds > 1 ? "first fitted fold" : "fit") +
          " against the normalised torque, with the fitted polynomials of degree 1, 2 and 3 (clamped to [0, 1] at run "
          "time).\n\n![blend](blend.png)\n";
  }
  write_output_file(in_dir(dir, kReportFile), md);  // atomic, checked against the inputs
  return warnings;
}

}  // namespace tsk::cli
