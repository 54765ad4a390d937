// Which joints become pose features (docs/method.md §8): those that move in the examples.
#pragma once
#include <vector>

namespace tsk {

struct ExampleSet;

// The skin joints (node indices, ascending) whose local rotation differs from rest by more than
// `min_angle` radians in at least one example.
std::vector<int> moving_joints(const ExampleSet& set, double min_angle = 1e-4);

}  // namespace tsk
