// An animation clip as torqueskin samples it: its checked tracks (key times and values read out of
// the asset's accessors), one per animated node property or torque channel. Filled by read_clips
// (animation/clip_reader.h) at load time; sampled by sample_clip (<torqueskin/animation.h>).
#pragma once
#include <string>
#include <vector>

#include "animation/keyframe_interpolation.h"

namespace tsk {

enum class TrackTarget { Translation, Rotation, Scale, Weights, Torque };

struct Track {
  TrackTarget target = TrackTarget::Translation;
  int node = -1;     // the animated node (Torque: the node carrying the extension)
  int channel = -1;  // Torque: the model's channel index (0 for layout version 1)
  Interpolation interpolation = Interpolation::Linear;
  int components = 0;                 // 3 (T, S), 4 (R, x y z w), 1 (torque), #targets (weights)
  std::vector<double> times, values;  // values as glTF stores them (CUBICSPLINE: in-tangent, value, out-tangent)
};

struct Clip {
  std::string name;               // as the file has it ("" when unnamed)
  double start = 0.0, end = 0.0;  // seconds: the earliest and latest key of its tracks
  std::vector<Track> tracks;
};

}  // namespace tsk
