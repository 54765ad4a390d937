// Velocities and accelerations of sampled motion by a local polynomial least-squares fit
// (Savitzky–Golay on any time grid): around frame k, y(t) ≈ a + b (t − t_k) + c (t − t_k)² + d (t − t_k)³
// over 2h + 1 frames (shifted inwards at the ends; the cubic term only with 5 frames or more), so
// y' = b and y'' = 2c, exact for constant acceleration.
#pragma once
#include <torqueskin/types.h>

#include <vector>

namespace tsk::dynamics {

struct Derivatives {
  Vec3 first = Vec3::Zero();
  Vec3 second = Vec3::Zero();
};

// The window of frame k among n frames: [first, first + size). size = 2·max(h, 1) + 1 ≤ n.
void derivative_window(size_t k, size_t n, int half_width, size_t& first, size_t& size);

// Derivatives at times[k] of values sampled at times[first .. first + size).
Derivatives local_polynomial_derivatives(const std::vector<double>& times, const Vec3* values, size_t first, size_t size, size_t k);

}  // namespace tsk::dynamics
