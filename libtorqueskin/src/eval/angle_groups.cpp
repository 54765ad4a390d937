// Examples grouped by the torque joint's angle: the folds of leave-one-angle-out cross-validation
// (`fit --formulation auto`) and of `eval --protocol extrapolate-angle=K`. Interpolating between
// training angles flatters per-vertex methods; holding whole angles out tests what a pose model is for.
#include <torqueskin/eval.h>
#include <torqueskin/skeleton.h>

#include <algorithm>

#include "model/pose_features.h"

namespace tsk {

double torque_joint_angle(const ExampleSet& set, size_t example) {
  const int n = set.torque_node;
  const Quat rest(rotation_part(set.skeleton.rest_local[n]));
  return relative_rotation(set.examples[example].local[n], rest.normalized()).norm();
}

std::vector<AngleGroup> torque_joint_angle_groups(const ExampleSet& set, const std::vector<size_t>& examples, double tolerance) {
  std::vector<std::pair<double, size_t>> by_angle;
  for (size_t i : examples) by_angle.emplace_back(torque_joint_angle(set, i), i);
  std::sort(by_angle.begin(), by_angle.end());
  std::vector<AngleGroup> groups;
  for (const auto& [angle, i] : by_angle) {
    // A new group where the angle leaves the current group's first angle by more than the tolerance.
    if (groups.empty() || angle - groups.back().angle > tolerance) groups.push_back(AngleGroup{angle, {}});
    groups.back().examples.push_back(i);
  }
  for (AngleGroup& g : groups) std::sort(g.examples.begin(), g.examples.end());
  return groups;
}

std::vector<AngleGroup> merge_angle_groups(const std::vector<AngleGroup>& groups, size_t max_groups) {
  if (max_groups == 0 || groups.size() <= max_groups) return groups;
  // Contiguous runs of neighbouring angles, as even in size as the division allows.
  std::vector<AngleGroup> merged;
  for (size_t m = 0; m < max_groups; ++m) {
    const size_t first = m * groups.size() / max_groups, last = (m + 1) * groups.size() / max_groups;
    AngleGroup g{groups[first].angle, {}};
    for (size_t k = first; k < last; ++k) g.examples.insert(g.examples.end(), groups[k].examples.begin(), groups[k].examples.end());
    std::sort(g.examples.begin(), g.examples.end());
    merged.push_back(std::move(g));
  }
  return merged;
}

}  // namespace tsk
