// The evaluation of torque-skinning fits: the paper's experiment (§IV; docs/method.md §6) — the nine
// combinations deg f_r × deg f_s ∈ {1,2,3}², each measured as the per-vertex squared distance
// between y(q_i, τ_i) and y_i — beside the baselines a user would otherwise run (plain LBS, the
// torque-blind predictor, pose-space correctives, the paper's formulation) on the same examples;
// the two-way ANOVA of the cells (stats.h) and the rule that recommends degrees; the raw errors as CSV.
//
// Inputs: ExampleSets (examples.h) to fit on and to measure on, FitOptions (fit.h).
// Outputs: DegreeStudy / MethodErrors. Shapes: `squared` tables are [row][welded vertex] (a row per
// measured example); gltf_vertex_errors expands them to glTF vertices through the weld map
// (ExampleSet::weld.weld_map); DegreeStudy::cells has 9 entries, f_r-major.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>
#include <torqueskin/stats.h>

#include <string>
#include <vector>

namespace tsk {

// ---- Accuracy of each method (eval/method_comparison.cpp)

struct MethodErrors {
  std::string method;
  std::vector<std::vector<double>> squared;  // [test example][welded vertex]
  double mean() const;                       // mean over examples and vertices
};

// Squared errors of a fitted model on examples `test` of `test_set` (same rig as the fit).
std::vector<std::vector<double>> model_squared_errors(const TorqueModel& model, const ExampleSet& fit_set, const ExampleSet& test_set,
                                                      const std::vector<size_t>& test);

// The baselines alone, fitted on `training` and measured on `test`: torque-blind, pose-space
// corrective, LBS (in that order). `options` are the torque model's (ridge, threads, anchors).
std::vector<MethodErrors> baseline_errors(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options);

// Fits every method on `training` of `fit_set` and measures it on `test` of `test_set`. `options`
// are the torque model's; the variants change only what makes them variants.
std::vector<MethodErrors> compare_methods(const ExampleSet& fit_set, const std::vector<size_t>& training, const ExampleSet& test_set,
                                          const std::vector<size_t>& test, const FitOptions& options);

// ---- Examples by the torque joint's angle (eval/angle_groups.cpp): the folds of leave-one-angle-out
// cross-validation and of the extrapolation protocol.

// |θ̃| of the torque joint in example `example`: the angle (radians) of its rotation relative to rest.
double torque_joint_angle(const ExampleSet& set, size_t example);

struct AngleGroup {
  double angle = 0.0;            // the group's smallest angle
  std::vector<size_t> examples;  // ascending
};

// `examples` grouped by torque-joint angle, ascending: a group starts at an angle more than
// `tolerance` (radians) above the current group's first.
std::vector<AngleGroup> torque_joint_angle_groups(const ExampleSet& set, const std::vector<size_t>& examples, double tolerance = 1e-3);

// At most `max_groups` groups (0 = no limit): contiguous runs of neighbouring angles merged.
std::vector<AngleGroup> merge_angle_groups(const std::vector<AngleGroup>& groups, size_t max_groups);

// ---- `--formulation auto` (eval/formulation_choice.cpp): the formulation chosen by
// leave-one-angle-out cross-validation on the set's (training) examples.

// At most this many folds (neighbouring angles merged), which bounds the fit time.
constexpr size_t kFormulationChoiceMaxFolds = 6;
// Passes of the alternating fit in each fold (the final fit runs to convergence): enough to rank.
constexpr int kFormulationChoicePasses = 3;

struct FormulationChoice {
  Formulation chosen = Formulation::LbsRelative;
  std::vector<Formulation> candidates;  // as compared (empty when no comparison ran)
  std::vector<double> cv_error;         // per candidate: held-out MSE / LBS's over the folds
  size_t folds = 0;                     // folds measured
  std::vector<std::string> notes;       // skipped folds, or why the first candidate was taken without comparison
};

// Fits each candidate on every fold (all examples but one angle group) and measures it on the group
// left out; the lowest total error wins (ties: the earlier candidate). With fewer than two angle
// groups, or no fold whose training examples reach both torque ends, the first candidate is taken
// and `notes` says why.
FormulationChoice choose_formulation(const ExampleSet& set, const FitOptions& options,
                                     const std::vector<Formulation>& candidates = {Formulation::LbsRelative, Formulation::Rest,
                                                                                   Formulation::RestLinear});

// ---- The nine (deg f_r, deg f_s) cells (eval/degree_study.cpp)

enum class StudyProtocol {
  InSample,          // fit on every example, measure on every example (the paper's protocol)
  Folds,             // fold f holds out the examples i with i % K == f; K = #examples is leave-one-out
  HeldOut,           // fit on every example, measure on a second manifest's examples
  ExtrapolateAngle,  // one fold: hold out the K angle groups of largest torque-joint angle, train on the rest
  LeaveOneAngleOut,  // fold g holds out angle group g (torque_joint_angle_groups, ascending angles)
};

// One fold of a protocol: the examples it trains on and the ones it measures (indices in the training
// manifest, or in the held-out one for HeldOut), both ascending.
struct StudyFold {
  std::vector<size_t> train, test;
  std::vector<double> train_angles, test_angles;  // angle protocols: the groups' angles (rad), ascending
};

// The folds of `protocol` on `set`: `k` is K of Folds and ExtrapolateAngle (ignored otherwise),
// `heldout_examples` the held-out manifest's example count (HeldOut only). Throws tsk::Error naming
// the manifest and what to do: K out of range; for the angle protocols fewer than two distinct
// torque-joint angles, or K not below the number of angle groups.
std::vector<StudyFold> study_folds(const ExampleSet& set, StudyProtocol protocol, size_t k, size_t heldout_examples = 0);

// The protocol's name as `eval --protocol` spells it ("extrapolate-angle=2", ...; "held-out").
std::string protocol_name(StudyProtocol protocol, size_t k);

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
  std::vector<StudyFold> plan;  // every fold, fitted or skipped (study_folds)
  std::vector<SkippedFold> skipped;
  // The first fitted fold's report and model (at FitOptions' degrees): the per-example weights the
  // polynomials are fitted to, for plots.
  FitReport first_report;
  TorqueModel first_model;

  const DegreeCell& cell(int fr, int fs) const { return cells[3 * (fr - 1) + (fs - 1)]; }
};

// `heldout` is used (and must be non-null) only with StudyProtocol::HeldOut, and must be of the same
// rig (check_heldout_rig); `folds` is K of Folds (2 ≤ K ≤ #examples) and of ExtrapolateAngle
// (1 ≤ K < #angle groups). Folds that would leave no training example at the minimum or maximum
// torque, or fewer than four distinct torques (a cubic needs four), are skipped and listed.
// Throws tsk::Error when no fold can be fitted.
DegreeStudy run_degree_study(const ExampleSet& set, const ExampleSet* heldout, StudyProtocol protocol, size_t folds,
                             const FitOptions& options, bool with_baselines = true);

// A held-out manifest must be of the training manifest's rig: the same glTF vertex count, welded
// vertex count and welded triangles, the same node count and node names, the same torque joint.
// Throws tsk::Error naming the held-out manifest, what differs and what to do (eval/heldout_rig.cpp).
void check_heldout_rig(const ExampleSet& training, const ExampleSet& heldout);

// ---- Several torque channels (docs/method.md §13)
struct ChannelSeparation {
  std::string name;      // the channel, as the manifest names it
  size_t triangles = 0;  // its triangles (of the active ones)
  double peak = 0.0;     // largest displacement of the channel alone at its maximum, over the test poses
  double outside = 0.0;  // the same on the welded vertices its triangles do not touch
};
struct ChannelStudy {
  size_t training_examples = 0, test_examples = 0, active_triangles = 0;
  double lbs_mse = 0.0, model_mse = 0.0, correctives_mse = 0.0;  // per welded vertex and test example
  std::vector<ChannelSeparation> separation;
};
// Fits `set` on every example and measures on `heldout` (in-sample when null): the model, pose-space
// correctives with every channel's torque as an input, LBS; and each channel's separability.
// Throws tsk::Error naming the manifest when the held-out set's rig or channels differ.
ChannelStudy run_channel_study(const ExampleSet& set, const ExampleSet* heldout, const FitOptions& options);

// Refuses (tsk::Error naming the held-out manifest) a held-out set whose torque channels are not the
// training manifest's, in number or in order (eval/heldout_rig.cpp).
void check_heldout_channels(const ExampleSet& training, const ExampleSet& heldout);

// ---- The degree study per torque channel (eval/channel_degree_study.cpp; docs/eval.md "Several
// torque channels"). One fit per fold; for each channel k, the nine (deg f_r, deg f_s) cells of
// channel k's polynomials refitted to the fold's per-example weights (FitReport::channel_w_r/_w_s)
// with every other channel at its fitted degrees; and for each connected group of channels whose
// triangle sets overlap (in the first fitted fold), the nine cells applied to the whole group at once.

struct ChannelDegreeCells {
  std::string name;               // the channel's name, or the group's names joined by '+'
  std::vector<size_t> channels;   // the channels varied (ascending; one for a channel)
  size_t triangles = 0;           // the triangles they affect (union, first fitted fold)
  std::vector<DegreeCell> cells;  // 9, f_r-major: rows as ChannelDegreeStudy::example
  const DegreeCell& cell(int fr, int fs) const { return cells[3 * (fr - 1) + (fs - 1)]; }
  // The glTF vertices the study measures (ascending): those whose welded vertex is a corner of one of
  // the channels' triangles (first fitted fold), every glTF vertex when they have none. The ANOVA, the
  // method table and the CSV rows cover these vertices only (region_weld_map).
  std::vector<uint32_t> region;
};

// The glTF vertices whose welded vertex is a corner of a triangle of any of `channels` (ascending).
std::vector<uint32_t> channel_region(const TorqueModel& model, const std::vector<size_t>& channels);

// The welded vertex of each of `c.region`'s glTF vertices, in order: a weld map for degree_grid and
// mean_gltf_vertex_error that covers the region only.
std::vector<uint32_t> region_weld_map(const ChannelDegreeCells& c, const std::vector<uint32_t>& weld_map);

struct ChannelDegreeStudy {
  std::vector<size_t> example, fold;         // per row: the measured example (its manifest's index) and its fold
  std::vector<ChannelDegreeCells> channels;  // one per torque channel, the manifest's order
  std::vector<ChannelDegreeCells> groups;    // channels sharing triangles, two or more each; may be empty
  std::vector<MethodErrors> baselines;       // pose-space correctives (every channel's torque an input), LBS
  size_t folds = 1;
  std::vector<StudyFold> plan;
  std::vector<SkippedFold> skipped;
  size_t active_triangles = 0;  // first fitted fold
};

// Protocols: InSample, Folds (2 ≤ K ≤ #examples) and HeldOut (`heldout` non-null, same rig and
// channels). The angle protocols are refused (tsk::Error naming the manifest): they hold out angles
// of one torque joint, and a several-channel model has several. Folds whose training examples leave a
// channel without its minimum or maximum, or with fewer than four distinct torques, are skipped and
// listed; throws when none can be fitted. `options`' degrees are every channel's fitted degrees.
ChannelDegreeStudy run_channel_degree_study(const ExampleSet& set, const ExampleSet* heldout, StudyProtocol protocol, size_t folds,
                                            const FitOptions& options);

// The connected groups of channels whose triangle lists overlap (two or more channels each, each
// ascending, ordered by their first channel).
std::vector<std::vector<size_t>> overlapping_channel_groups(const TorqueModel& model);

// ---- Paired per-vertex comparisons (eval/paired_comparison.cpp), `eval --paired`
//
// Every cell and baseline against the best cell (the lowest mean of the nine), paired on the units of
// the ANOVA: per glTF vertex (averaged over the rows) with `per_vertex`, else per (row, glTF vertex).
// The differences are method − best; p is two-sided, p_holm Holm-adjusted over the listed family.
struct PairedMethodTest {
  std::string method;
  int fr = 0, fs = 0;  // the cell's degrees; 0 for a baseline
  stats::PairedComparison test;
  double p_holm = 1.0;
};

struct PairedComparisons {
  int best_fr = 0, best_fs = 0;
  std::vector<PairedMethodTest> rows;  // the other eight cells (f_r-major), then the baselines
};

PairedComparisons paired_against_best(const DegreeStudy& study, const std::vector<uint32_t>& weld_map, bool per_vertex);

// The nine cells of one fit (f_r-major), measured on `test` of `test_set` (rows in `test` order).
std::vector<DegreeCell> measure_degree_cells(const TorqueModel& fitted, const FitReport& report, const ExampleSet& fit_set,
                                             const ExampleSet& test_set, const std::vector<size_t>& test, int threads);

// The rows of one method (a cell or a baseline) expanded to glTF vertices through the weld map, in
// the order the CSV lists them: row-major (row, glTF vertex). `per_vertex` averages each glTF
// vertex over the rows instead (the paper's n per cell = the vertex count).
std::vector<double> gltf_vertex_errors(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map,
                                       bool per_vertex);

// The mean of gltf_vertex_errors(squared, weld_map, per_vertex): a method's MSE as eval reports it
// (0 for no rows).
double mean_gltf_vertex_error(const std::vector<std::vector<double>>& squared, const std::vector<uint32_t>& weld_map, bool per_vertex);

// ---- Changing the blend degrees without refitting (eval/blend_degrees.cpp)
//
// Everything a fit computes except f_r and f_s is independent of the degrees (docs/method.md §4), and the
// per-example weights the polynomials are fitted to are in the FitReport. `eval` uses this to study
// the nine cells from one fit per fold; `fit --fr-degree auto` to apply its choice.

// `fitted` with f_r, f_s refitted at the given degrees to report.tau_hat / w_r / w_s, rounded to
// float32 as fit_model stores them, so the result equals fit_model(..., degrees) bit for bit.
// Throws tsk::Error when the weights cannot support a degree (too few distinct torques), or when
// the report holds no weights (a torque-blind fit).
TorqueModel with_blend_degrees(const TorqueModel& fitted, const FitReport& report, int fr_degree, int fs_degree);

// Several channels: `fitted` with the polynomials of `channels` (indices into model.channels) refitted
// at the given degrees to report.channel_tau_hat / channel_w_r / channel_w_s, rounded to float32, so
// the result equals a fit at those degrees (for those channels) bit for bit. Throws tsk::Error as
// with_blend_degrees, or when a channel index is out of range.
TorqueModel with_channel_blend_degrees(const TorqueModel& fitted, const FitReport& report, const std::vector<size_t>& channels,
                                       int fr_degree, int fs_degree);

// Coefficients c_0..c_degree (f(t) = Σ c_d t^d) of the least-squares fit to (t_i, w_i) (the blend
// polynomials' fit, fit/blend_polynomial.cpp). Throws tsk::Error when there are fewer distinct t_i
// than degree + 1; also for degree < 0, different lengths, or non-finite values.
std::vector<double> fit_blend_polynomial(const std::vector<double>& t, const std::vector<double>& w, int degree);

// ---- The degree choice (eval/degree_choice.cpp): the two-way ANOVA (factors fr_degree, fs_degree)
// and the recommendation rule shared by `eval` and `fit --fr-degree auto --fs-degree auto`.

// The 3×3 grid of cell statistics (A = fr_degree, B = fs_degree, levels "1".."3") over glTF
// vertices: one value per (row, glTF vertex), or with per_vertex one per glTF vertex averaged over
// the rows. Values enter in the CSV's order, so `torqueskin stats` on the CSV sees the same sums.
stats::CellGrid degree_grid(const DegreeStudy& study, const std::vector<uint32_t>& weld_map, bool per_vertex);

// The rule (docs/eval.md "Recommendation"): among the candidate cells (all nine, or the row/column
// of a fixed degree), b is the cell with the lowest mean. Cell c is "not significantly worse" than b
// when the Scheffé test of m_c − m_b over the family of the k candidate cells,
//   F = (m_c − m_b)² / ((k − 1) · MS_res · (1/n_c + 1/n_b)),  p = P(F(k − 1, df_res) > F),
// with MS_res and df_res of the two-way ANOVA, gives p ≥ alpha. The recommendation is the
// acceptable cell of lowest deg f_r + deg f_s; ties go to the lower f_s, then the lower f_r.
struct DegreeRecommendation {
  int fr = 0, fs = 0;            // recommended
  int best_fr = 0, best_fs = 0;  // lowest mean
  double alpha = 0.05;
  std::vector<int> candidate;     // cell indices (f_r-major) considered
  std::vector<double> p_vs_best;  // per cell (9): Scheffé p of the difference to the best; NaN if not a candidate
};

// fixed_fr / fixed_fs: 0 = free, 1..3 = that degree is given. Throws tsk::Error when the ANOVA's
// residual is degenerate.
DegreeRecommendation recommend_degrees(const stats::CellGrid& grid, const stats::AnovaTable& anova, double alpha, int fixed_fr = 0,
                                       int fixed_fs = 0);

// `fit --fr-degree auto`: the rule (unit vertex) on the in-sample errors of a fit on every example
// of `set`, reusing its predictors, exactly as `eval --protocol in-sample` decides.
DegreeRecommendation choose_degrees_in_sample(const ExampleSet& set, const TorqueModel& fitted, const FitReport& report, double alpha,
                                              int fixed_fr, int fixed_fs, int threads);

// The grid of any nine cells (f_r-major), as degree_grid.
stats::CellGrid degree_grid(const std::vector<DegreeCell>& cells, const std::vector<uint32_t>& weld_map, bool per_vertex);

// `fit --fr-degree auto` with several channels: per channel, the rule (unit vertex) on the in-sample
// errors of channel k's nine cells on its region (channel_region), the other channels at their fitted
// degrees, as `eval` decides.
std::vector<DegreeRecommendation> choose_channel_degrees_in_sample(const ExampleSet& set, const TorqueModel& fitted,
                                                                   const FitReport& report, double alpha, int fixed_fr, int fixed_fs,
                                                                   int threads);

// One sentence stating the rule with its alpha, for reports.
std::string recommendation_rule(double alpha);

// ---- The raw errors of the nine cells as CSV (`eval --csv`): fr_degree,fs_degree,example,vertex,sq_error,
// one row per (cell, measured example, glTF vertex), values with 17 significant digits (exact
// round trip). `torqueskin stats` reads it as is (factors: the first two columns; value: the last).

// `example` is the 0-based index in the measured manifest; `vertex` the 0-based glTF vertex index
// over the rig mesh's primitives in order (each gets its welded vertex's error). Throws tsk::Error
// naming the file, the line and the column, before writing anything, when an error is not a finite
// number; tsk::FileError when the file cannot be written.
void write_degree_csv(const std::string& path, const DegreeStudy& study, const std::vector<uint32_t>& weld_map);

// Several channels: channel,fr_degree,fs_degree,example,vertex,sq_error, the channels' cells in
// order, then the groups' (`channel` is the group's name, e.g. "elbow+shoulder"; quoted when it
// holds a comma or a quote), each with the rows of its region only (ChannelDegreeCells::region).
// `torqueskin stats` reports such a file per channel. Throws as above.
void write_channel_degree_csv(const std::string& path, const ChannelDegreeStudy& study, const std::vector<uint32_t>& weld_map);

}  // namespace tsk
