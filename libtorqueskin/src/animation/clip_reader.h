// Reading and checking every animation of an asset against the model loaded from it: channels and
// samplers of the raw glTF JSON (tinygltf drops KHR_animation_pointer channels, which have no
// target.node), key data through a KeyframeData (the loader's tinygltf accessors, or lint's own).
// Problems go to an IssueSink with TSK_ANIMATION_* codes and /animations/i/channels/j pointers, so
// load (ThrowingSink) and lint (Collector) refuse the same files with the same words.
#pragma once
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "animation/clip.h"
#include "issues/issue_sink.h"

namespace tsk {

// The fields of an accessor the checks need before any byte is read.
struct KeyframeAccessor {
  int component_type = 0;  // glTF componentType (5120…5126)
  int components = 0;      // 1 SCALAR … 16 MAT4
  bool normalized = false;
  uint64_t count = 0;
  bool has_view = false;      // false: zeros (plus sparse substitutions)
  uint64_t sparse_count = 0;  // substitutions (0 when not sparse)
};

class KeyframeData {
 public:
  virtual ~KeyframeData() = default;
  // False when `index` names no usable accessor (the reader reports it).
  virtual bool describe(int64_t index, KeyframeAccessor& out) const = 0;
  // count × components values. False (or tsk::Error) when its bytes cannot be read; the caller has
  // bounded `count` by then, so nothing unbounded is allocated.
  // `where` names the sampler property that reads it (for messages).
  virtual bool read(int64_t index, const std::string& where, std::vector<double>& out) const = 0;
};

// The model the clips are checked against.
struct ClipModelTarget {
  int node = -1;                                  // the node carrying the loaded model's TSK_torque_skinning
  int64_t mesh = -1;                              // that node's mesh
  bool several_channels = false;                  // layout version 2 (`torques/K/value`), else version 1 (`torque/value`)
  std::vector<std::pair<double, double>> ranges;  // per channel: [min, max]
};

// `root`: the whole glTF JSON. Every animation, in order (a clip with errors keeps the tracks that
// passed; the sink has been told about the rest).
std::vector<Clip> read_clips(const nlohmann::json& root, const ClipModelTarget& target, const KeyframeData& data, IssueSink& sink);

}  // namespace tsk
