#pragma once
// π and one degree in radians, for the synth samples' angles (given in degrees, used in radians).
namespace tsk::synth {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

}  // namespace tsk::synth
