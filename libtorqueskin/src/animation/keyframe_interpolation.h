// glTF 2.0 keyframe interpolation (the spec's Appendix C): STEP, LINEAR (slerp for rotations, along
// the shorter arc) and CUBICSPLINE (cubic Hermite with the tangents scaled by the key interval;
// rotations normalised afterwards). Times before the first key take the first key's value, after the
// last key the last's.
#pragma once
#include <string>
#include <vector>

namespace tsk {

enum class Interpolation { Step, Linear, CubicSpline };

// The sampler's `interpolation` ("" = absent = LINEAR); false for any other name.
bool interpolation_from_name(const std::string& name, Interpolation& out);
const char* interpolation_name(Interpolation mode);

// `times`: n ≥ 1 key times, strictly increasing. `values`: n × components (STEP, LINEAR) or
// n × 3 × components (CUBICSPLINE: per key its in-tangent, value, out-tangent), as glTF stores them.
// `quaternion`: the components are (x, y, z, w) rotations (components must be 4). Writes
// `components` values to `out`. Inputs are trusted: the clip reader has checked their shapes.
void interpolate_keys(const std::vector<double>& times, const std::vector<double>& values, int components, Interpolation mode,
                      bool quaternion, double time, double* out);

}  // namespace tsk
