#include "eval/degree_study.h"

#include <algorithm>
#include <cmath>

#include "eval/blend_degrees.h"
#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "util/parallel.h"

namespace tsk {

double DegreeCell::mean() const { return MethodErrors{"", squared}.mean(); }

namespace {

// Why `train` cannot support every cell, or "" when it can (the checks fit_model and the cubic need).
std::string unfit_reason(const ExampleSet& set, const std::vector<size_t>& train) {
  const double eps = 1e-9 * (set.torque_max - set.torque_min);
  bool lo = false, hi = false;
  std::vector<double> tau;
  for (size_t i : train) {
    const double t = set.examples[i].torque;
    lo = lo || std::abs(t - set.torque_min) <= eps;
    hi = hi || std::abs(t - set.torque_max) <= eps;
    tau.push_back(t);
  }
  if (!lo) return "no training example at the minimum torque";
  if (!hi) return "no training example at the maximum torque";
  std::sort(tau.begin(), tau.end());
  if (std::unique(tau.begin(), tau.end()) - tau.begin() < 4) return "fewer than four distinct training torques (a cubic f needs four)";
  return "";
}

void append(std::vector<std::vector<double>>& to, std::vector<std::vector<double>>&& rows) {
  for (auto& r : rows) to.push_back(std::move(r));
}

}  // namespace

DegreeStudy run_degree_study(const ExampleSet& set, const ExampleSet* heldout, StudyProtocol protocol, size_t folds,
                             const FitOptions& options, bool with_baselines) {
  if (protocol == StudyProtocol::HeldOut && !heldout) throw Error("run_degree_study: the held-out protocol needs a held-out example set");
  if (protocol == StudyProtocol::HeldOut) check_heldout_rig(set, *heldout);
  DegreeStudy study;
  for (int fr = 1; fr <= 3; ++fr)
    for (int fs = 1; fs <= 3; ++fs) study.cells.push_back({fr, fs, {}});
  const ExampleSet& test_set = protocol == StudyProtocol::HeldOut ? *heldout : set;
  study.plan = study_folds(set, protocol, folds, test_set.examples.size());
  study.folds = study.plan.size();
  bool first = true;
  for (size_t f = 0; f < study.plan.size(); ++f) {
    const std::vector<size_t>& train = study.plan[f].train;
    const std::vector<size_t>& test = study.plan[f].test;
    if (test.empty()) continue;
    if (const std::string why = unfit_reason(set, train); !why.empty()) {
      study.skipped.push_back({f, why});
      continue;
    }
    FitOptions opt = options;
    opt.progress = nullptr;
    FitVariant variant;
    variant.training = train;
    FitReport report;
    const TorqueModel fitted = fit_model(set, opt, variant, &report);
    std::vector<DegreeCell> cells = measure_degree_cells(fitted, report, set, test_set, test, options.threads);
    for (size_t c = 0; c < 9; ++c) append(study.cells[c].squared, std::move(cells[c].squared));
    if (with_baselines) {
      std::vector<MethodErrors> b = baseline_errors(set, train, test_set, test, options);
      if (study.baselines.empty()) {
        for (auto& m : b) study.baselines.push_back({m.method, {}});
      }
      for (size_t m = 0; m < b.size(); ++m) append(study.baselines[m].squared, std::move(b[m].squared));
    }
    for (size_t i : test) {
      study.example.push_back(i);
      study.fold.push_back(f);
    }
    if (first) {
      study.first_report = std::move(report);
      study.first_model = fitted;
      first = false;
    }
  }
  if (first) {
    std::string why = set.manifest.path + ": no fold of --protocol " + protocol_name(protocol, folds) + " could be fitted";
    if (!study.skipped.empty()) why += " (fold " + std::to_string(study.skipped.front().fold) + ": " + study.skipped.front().reason + ")";
    const bool by_angle = protocol == StudyProtocol::ExtrapolateAngle || protocol == StudyProtocol::LeaveOneAngleOut;
    throw Error(why + (by_angle ? "; every training set needs examples at the minimum and maximum torque and four distinct torques: "
                                  "add such examples at the other angles, or use --protocol loo or in-sample"
                                : "; use fewer folds or the in-sample protocol"));
  }
  return study;
}

std::vector<DegreeCell> measure_degree_cells(const TorqueModel& fitted, const FitReport& report, const ExampleSet& fit_set,
                                             const ExampleSet& test_set, const std::vector<size_t>& test, int threads) {
  std::vector<DegreeCell> cells;
  for (int fr = 1; fr <= 3; ++fr)
    for (int fs = 1; fs <= 3; ++fs) cells.push_back({fr, fs, {}});
  // The nine cells share the fit; each evaluation is independent (one evaluator per cell).
  parallel_for(9, resolve_threads(threads), [&](size_t c) {
    const TorqueModel m = with_blend_degrees(fitted, report, cells[c].fr, cells[c].fs);
    cells[c].squared = model_squared_errors(m, fit_set, test_set, test);
  });
  return cells;
}

std::vector<double> gltf_vertex_errors(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map,
                                       bool per_vertex) {
  std::vector<double> out;
  if (per_vertex) {
    out.assign(weld_map.size(), 0.0);
    if (squared.empty()) return out;
    for (size_t v = 0; v < weld_map.size(); ++v) {
      double s = 0.0;
      for (const auto& row : squared) s += row[weld_map[v]];
      out[v] = s / static_cast<double>(squared.size());
    }
    return out;
  }
  out.reserve(squared.size() * weld_map.size());
  for (const auto& row : squared)
    for (uint32_t w : weld_map) out.push_back(row[w]);
  return out;
}

double mean_gltf_vertex_error(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map, bool per_vertex) {
  const std::vector<double> e = gltf_vertex_errors(squared, weld_map, per_vertex);
  double s = 0.0;
  for (double v : e) s += v;
  return e.empty() ? 0.0 : s / static_cast<double>(e.size());
}

}  // namespace tsk
