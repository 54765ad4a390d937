// The paper's experiment (§IV; docs/method.md §6): the nine combinations deg f_r × deg f_s ∈ {1,2,3}²,
// each measured as the per-vertex squared distance between y(q_i, τ_i) and y_i, beside the
// baselines a user would otherwise run (LBS, torque-blind, pose-space correctives) on the same
// examples. One fit_model per fold provides predictors and per-example weights; only the blend
// polynomials change from cell to cell (eval/blend_degrees.h).
#pragma once
#include <torqueskin/fit.h>

#include <string>
#include <vector>

#include "eval/method_comparison.h"

namespace tsk {

struct ExampleSet;

enum class StudyProtocol {
  InSample,  // fit on every example, measure on every example (the paper's protocol)
  Folds,     // fold f holds out the examples i with i % K == f; K = #examples is leave-one-out
  HeldOut,   // fit on every example, measure on a second manifest's examples
};

struct DegreeCell {
  int fr = 1, fs = 1;
  std::vector<std::vector<double>> squared;  // [row][welded vertex]
  double mean() const;
};

struct SkippedFold {
  size_t fold = 0;
  std::string reason;
};

struct DegreeStudy {
  // Per row of every error table: the index of the measured example in its manifest (the training
  // manifest, or the held-out one), and the fold it was measured in.
  std::vector<size_t> example, fold;
  std::vector<DegreeCell> cells;        // 9, f_r-major: cells[3 * (fr - 1) + (fs - 1)]
  std::vector<MethodErrors> baselines;  // torque-blind, pose-space corrective, LBS (same rows)
  size_t folds = 1;
  std::vector<SkippedFold> skipped;
  // The first fitted fold's report and model (at FitOptions' degrees): the per-example weights the
  // polynomials are fitted to, for plots.
  FitReport first_report;
  TorqueModel first_model;

  const DegreeCell& cell(int fr, int fs) const { return cells[3 * (fr - 1) + (fs - 1)]; }
};

// `heldout` is used (and must be non-null) only with StudyProtocol::HeldOut; `folds` only with
// Folds (2 ≤ K ≤ #examples). Folds that would leave no training example at the minimum or maximum
// torque, or fewer than four distinct torques (a cubic needs four), are skipped and listed.
// Throws tsk::Error when no fold can be fitted.
DegreeStudy run_degree_study(const ExampleSet& set, const ExampleSet* heldout, StudyProtocol protocol, size_t folds,
                             const FitOptions& options, bool with_baselines = true);

// The nine cells of one fit (f_r-major), measured on `test` of `test_set` (rows in `test` order).
std::vector<DegreeCell> measure_degree_cells(const TorqueModel& fitted, const FitReport& report, const ExampleSet& fit_set,
                                             const ExampleSet& test_set, const std::vector<size_t>& test, int threads);

// The rows of one method (a cell or a baseline) expanded to glTF vertices through the weld map, in
// the order the CSV lists them: row-major (row, glTF vertex). `per_vertex` averages each glTF
// vertex over the rows instead (the paper's n per cell = the vertex count).
std::vector<double> gltf_vertex_errors(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map,
                                       bool per_vertex);

}  // namespace tsk
