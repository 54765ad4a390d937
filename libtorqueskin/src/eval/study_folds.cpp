// The folds of every `eval` protocol: which examples each fold trains on and which it measures.
// The angle protocols hold out whole torque-joint angles, so a method is measured at angles it never
// saw (interpolating between training angles flatters per-vertex correctives).
#include "eval/study_folds.h"

#include <algorithm>
#include <cstdio>

namespace tsk {

namespace {

double degrees(double radians) { return radians * 180.0 / 3.14159265358979323846; }

std::string angle_list(const std::vector<AngleGroup>& groups) {
  std::string out;
  for (const AngleGroup& g : groups) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.4g deg", out.empty() ? "" : ", ", degrees(g.angle));
    out += buf;
  }
  return out;
}

std::vector<size_t> all_examples(size_t n) {
  std::vector<size_t> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = i;
  return out;
}

// The angle groups of every training example; throws unless there are at least two.
std::vector<AngleGroup> angle_groups_or_throw(const ExampleSet& set, StudyProtocol protocol, size_t k) {
  std::vector<AngleGroup> groups = torque_joint_angle_groups(set, all_examples(set.examples.size()));
  if (groups.size() < 2)
    throw Error(set.manifest.path + ": --protocol " + protocol_name(protocol, k) +
                " holds out whole torque-joint angles, but every example has the torque joint '" + set.skeleton.label(set.torque_node) +
                "' at one angle (" + angle_list(groups) + "); add examples at other angles, or use --protocol loo or kfold=K");
  return groups;
}

// A fold holding out the groups [first, last) of `groups`.
StudyFold angle_fold(const std::vector<AngleGroup>& groups, size_t first, size_t last) {
  StudyFold f;
  for (size_t g = 0; g < groups.size(); ++g) {
    const bool held = g >= first && g < last;
    std::vector<size_t>& to = held ? f.test : f.train;
    to.insert(to.end(), groups[g].examples.begin(), groups[g].examples.end());
    (held ? f.test_angles : f.train_angles).push_back(groups[g].angle);
  }
  std::sort(f.train.begin(), f.train.end());
  std::sort(f.test.begin(), f.test.end());
  return f;
}

}  // namespace

std::string protocol_name(StudyProtocol protocol, size_t k) {
  switch (protocol) {
    case StudyProtocol::InSample: return "in-sample";
    case StudyProtocol::Folds: return "kfold=" + std::to_string(k);
    case StudyProtocol::HeldOut: return "held-out";
    case StudyProtocol::ExtrapolateAngle: return "extrapolate-angle=" + std::to_string(k);
    case StudyProtocol::LeaveOneAngleOut: return "leave-one-angle-out";
  }
  return "?";
}

std::vector<StudyFold> study_folds(const ExampleSet& set, StudyProtocol protocol, size_t k, size_t heldout_examples) {
  const size_t n = set.examples.size();
  std::vector<StudyFold> folds;
  switch (protocol) {
    case StudyProtocol::InSample: folds.push_back({all_examples(n), all_examples(n), {}, {}}); break;
    case StudyProtocol::HeldOut: folds.push_back({all_examples(n), all_examples(heldout_examples), {}, {}}); break;
    case StudyProtocol::Folds:
      if (k < 2 || k > n)
        throw Error(set.manifest.path + ": kfold=K needs 2 <= K <= " + std::to_string(n) + " (the number of examples); got " +
                    std::to_string(k));
      for (size_t f = 0; f < k; ++f) {
        StudyFold fold;
        for (size_t i = 0; i < n; ++i) (i % k == f ? fold.test : fold.train).push_back(i);
        folds.push_back(std::move(fold));
      }
      break;
    case StudyProtocol::ExtrapolateAngle: {
      const std::vector<AngleGroup> groups = angle_groups_or_throw(set, protocol, k);
      if (k < 1 || k >= groups.size())
        throw Error(set.manifest.path + ": extrapolate-angle=K needs 1 <= K < " + std::to_string(groups.size()) +
                    " (the number of distinct torque-joint angles: " + angle_list(groups) +
                    "), so that some angles are left to train on; got " + std::to_string(k) + "; use a smaller K");
      folds.push_back(angle_fold(groups, groups.size() - k, groups.size()));
      break;
    }
    case StudyProtocol::LeaveOneAngleOut: {
      const std::vector<AngleGroup> groups = angle_groups_or_throw(set, protocol, k);
      for (size_t g = 0; g < groups.size(); ++g) folds.push_back(angle_fold(groups, g, g + 1));
      break;
    }
  }
  return folds;
}

}  // namespace tsk
