// The degree study per torque channel (docs/eval.md "Several torque channels"): every prediction but
// the blend polynomials is independent of the degrees (fit/channel_fit.h fits the predictors and the
// per-example weights with its own pinned polynomials), so one fit per fold gives every channel's nine
// cells by refitting only that channel's f_r, f_s to its weights (with_channel_blend_degrees).
#include "eval/channel_degree_study.h"

#include <torqueskin/evaluate.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "eval/heldout_rig.h"
#include "fit/example_set.h"
#include "fit/fit_internal.h"
#include "fit/pose_space_baseline.h"
#include "model/blend_polynomial.h"
#include "util/parallel.h"

namespace tsk {

namespace {

// Why `train` cannot support every cell of every channel, or "" when it can.
std::string channel_unfit_reason(const ExampleSet& set, const std::vector<size_t>& train) {
  for (size_t k = 0; k < set.channels.size(); ++k) {
    const TorqueChannelRange& c = set.channels[k];
    const double eps = 1e-9 * (c.max - c.min);
    bool lo = false, hi = false;
    std::vector<double> tau;
    for (size_t i : train) {
      const double t = set.examples[i].torques[k];
      lo = lo || std::abs(t - c.min) <= eps;
      hi = hi || std::abs(t - c.max) <= eps;
      tau.push_back(t);
    }
    const std::string who = "channel '" + c.name + "': ";
    if (!lo) return who + "no training example at its minimum torque";
    if (!hi) return who + "no training example at its maximum torque";
    std::sort(tau.begin(), tau.end());
    if (std::unique(tau.begin(), tau.end()) - tau.begin() < 4)
      return who + "fewer than four distinct training torques (a cubic f needs four)";
  }
  return "";
}

void append(std::vector<std::vector<double>>& to, std::vector<std::vector<double>>&& rows) {
  for (auto& r : rows) to.push_back(std::move(r));
}

double squared_distance(const Vec3& a, const Vec3& b) { return (a - b).squaredNorm(); }

// Pose-space correctives (every channel's τ̂ an input) and LBS, fitted on `train`, on `test`.
std::vector<MethodErrors> channel_baselines(const ExampleSet& set, const std::vector<size_t>& train, const ExampleSet& test_set,
                                            const std::vector<size_t>& test, const FitOptions& opt) {
  const PoseSpaceBaseline psd = fit_pose_space_baseline(set, train, opt.ridge, opt.threads);
  std::vector<MethodErrors> out{{"pose-space corrective", {}}, {"LBS", {}}};
  const size_t K = set.channels.size();
  std::vector<double> tau_hat(K);
  std::vector<Vec3> y;
  for (size_t i : test) {
    const Example& e = test_set.examples[i];
    for (size_t k = 0; k < K; ++k) tau_hat[k] = normalized_torque(e.torques[k], set.channels[k].min, set.channels[k].max);
    evaluate_pose_space_baseline(psd, set, e.local, tau_hat.data(), y);
    std::vector<double> sp(y.size()), sl(y.size());
    for (size_t v = 0; v < y.size(); ++v) {
      sp[v] = squared_distance(y[v], e.shape[v]);
      sl[v] = squared_distance(e.lbs[v], e.shape[v]);
    }
    out[0].squared.push_back(std::move(sp));
    out[1].squared.push_back(std::move(sl));
  }
  return out;
}

// The channels' cells, measured on their region (every glTF vertex when they affect no triangle).
ChannelDegreeCells empty_cells(const TorqueModel& fitted, const std::string& name, std::vector<size_t> channels, size_t triangles) {
  ChannelDegreeCells c{name, std::move(channels), triangles, {}, {}};
  for (int fr = 1; fr <= 3; ++fr)
    for (int fs = 1; fs <= 3; ++fs) c.cells.push_back({fr, fs, {}});
  c.region = channel_region(fitted, c.channels);
  if (c.region.empty()) {
    c.region.resize(fitted.weld_map.size());
    std::iota(c.region.begin(), c.region.end(), uint32_t{0});
  }
  return c;
}

// The triangles the channels affect together (their lists' union).
size_t union_size(const TorqueModel& m, const std::vector<size_t>& channels) {
  std::vector<uint32_t> all;
  for (size_t k : channels) all.insert(all.end(), m.channels[k].triangles.begin(), m.channels[k].triangles.end());
  std::sort(all.begin(), all.end());
  return static_cast<size_t>(std::unique(all.begin(), all.end()) - all.begin());
}

// The nine cells of the channels `varied`, from one fit, measured on `test` (rows in `test` order).
std::vector<DegreeCell> measure_channel_cells(const TorqueModel& fitted, const FitReport& report, const std::vector<size_t>& varied,
                                              const ExampleSet& fit_set, const ExampleSet& test_set, const std::vector<size_t>& test,
                                              int threads) {
  std::vector<DegreeCell> cells;
  for (int fr = 1; fr <= 3; ++fr)
    for (int fs = 1; fs <= 3; ++fs) cells.push_back({fr, fs, {}});
  parallel_for(9, resolve_threads(threads), [&](size_t c) {
    const TorqueModel m = with_channel_blend_degrees(fitted, report, varied, cells[c].fr, cells[c].fs);
    cells[c].squared = model_squared_errors(m, fit_set, test_set, test);
  });
  return cells;
}

}  // namespace

std::vector<uint32_t> channel_region(const TorqueModel& model, const std::vector<size_t>& channels) {
  std::vector<char> corner(model.rest_positions.size() / 3, 0);
  for (size_t k : channels)
    for (uint32_t t : model.channels[k].triangles)
      for (uint32_t w : model.triangles.at(model.active_triangles.at(t))) corner.at(w) = 1;
  std::vector<uint32_t> region;
  for (size_t v = 0; v < model.weld_map.size(); ++v)
    if (corner[model.weld_map[v]]) region.push_back(static_cast<uint32_t>(v));
  return region;
}

std::vector<uint32_t> region_weld_map(const ChannelDegreeCells& c, const std::vector<uint32_t>& weld_map) {
  std::vector<uint32_t> out;
  out.reserve(c.region.size());
  for (uint32_t v : c.region) out.push_back(weld_map[v]);
  return out;
}

std::vector<std::vector<size_t>> overlapping_channel_groups(const TorqueModel& model) {
  const size_t K = model.channels.size();
  // Union-find over channels: two channels join when a triangle is in both lists.
  std::vector<size_t> root(K);
  std::iota(root.begin(), root.end(), size_t{0});
  auto find = [&](size_t k) {
    while (root[k] != k) k = root[k] = root[root[k]];
    return k;
  };
  std::vector<int> owner(model.active_triangles.size(), -1);
  for (size_t k = 0; k < K; ++k)
    for (uint32_t t : model.channels[k].triangles) {
      if (owner[t] < 0) {
        owner[t] = static_cast<int>(k);
        continue;
      }
      const size_t a = find(static_cast<size_t>(owner[t])), b = find(k);
      if (a != b) root[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::vector<size_t>> groups;
  std::vector<int> group_of(K, -1);
  for (size_t k = 0; k < K; ++k) {
    const size_t r = find(k);
    if (group_of[r] < 0) {
      group_of[r] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<size_t>(group_of[r])].push_back(k);
  }
  groups.erase(std::remove_if(groups.begin(), groups.end(), [](const std::vector<size_t>& g) { return g.size() < 2; }), groups.end());
  return groups;
}

ChannelDegreeStudy run_channel_degree_study(const ExampleSet& set, const ExampleSet* heldout, StudyProtocol protocol, size_t folds,
                                            const FitOptions& options) {
  if (protocol == StudyProtocol::ExtrapolateAngle || protocol == StudyProtocol::LeaveOneAngleOut)
    throw Error(set.manifest.path + ": --protocol " + protocol_name(protocol, folds) + " holds out the angles of one torque joint, but " +
                std::to_string(set.channels.size()) +
                " torque channels have several; use --protocol in-sample, loo or kfold=K, or --heldout");
  if (protocol == StudyProtocol::HeldOut && !heldout)
    throw Error("run_channel_degree_study: the held-out protocol needs a held-out example set");
  if (protocol == StudyProtocol::HeldOut) {
    check_heldout_rig(set, *heldout);
    check_heldout_channels(set, *heldout);
  }
  const ExampleSet& test_set = protocol == StudyProtocol::HeldOut ? *heldout : set;
  ChannelDegreeStudy study;
  study.plan = study_folds(set, protocol, folds, test_set.examples.size());
  study.folds = study.plan.size();
  bool first = true;
  for (size_t f = 0; f < study.plan.size(); ++f) {
    const std::vector<size_t>& train = study.plan[f].train;
    const std::vector<size_t>& test = study.plan[f].test;
    if (test.empty()) continue;
    if (const std::string why = channel_unfit_reason(set, train); !why.empty()) {
      study.skipped.push_back({f, why});
      continue;
    }
    FitOptions opt = options;
    opt.progress = nullptr;
    FitVariant variant;
    variant.training = train;
    FitReport report;
    const TorqueModel fitted = fit_model(set, opt, variant, &report);
    if (first) {
      // The channels and groups are those of the first fitted fold (the regions can differ slightly
      // between folds; the grouping must not).
      study.active_triangles = fitted.active_triangles.size();
      for (size_t k = 0; k < set.channels.size(); ++k)
        study.channels.push_back(empty_cells(fitted, set.channels[k].name, {k}, fitted.channels[k].triangles.size()));
      for (const std::vector<size_t>& g : overlapping_channel_groups(fitted)) {
        std::string name;
        for (size_t k : g) name += (name.empty() ? "" : "+") + set.channels[k].name;
        study.groups.push_back(empty_cells(fitted, name, g, union_size(fitted, g)));
      }
      first = false;
    }
    for (std::vector<ChannelDegreeCells>* list : {&study.channels, &study.groups})
      for (ChannelDegreeCells& c : *list) {
        std::vector<DegreeCell> cells = measure_channel_cells(fitted, report, c.channels, set, test_set, test, options.threads);
        for (size_t i = 0; i < 9; ++i) append(c.cells[i].squared, std::move(cells[i].squared));
      }
    std::vector<MethodErrors> b = channel_baselines(set, train, test_set, test, opt);
    if (study.baselines.empty())
      for (auto& m : b) study.baselines.push_back({m.method, {}});
    for (size_t m = 0; m < b.size(); ++m) append(study.baselines[m].squared, std::move(b[m].squared));
    for (size_t i : test) {
      study.example.push_back(i);
      study.fold.push_back(f);
    }
  }
  if (first) {
    std::string why = set.manifest.path + ": no fold of --protocol " + protocol_name(protocol, folds) + " could be fitted";
    if (!study.skipped.empty()) why += " (fold " + std::to_string(study.skipped.front().fold) + ": " + study.skipped.front().reason + ")";
    throw Error(why + "; use fewer folds or the in-sample protocol");
  }
  return study;
}

}  // namespace tsk
