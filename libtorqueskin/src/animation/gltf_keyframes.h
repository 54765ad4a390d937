// The loader's KeyframeData (animation/clip_reader.h): accessors of the tinygltf model, read with
// io/accessor.h's bounds checks.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "animation/clip_reader.h"

namespace tinygltf {
class Model;
}

namespace tsk {

class GltfKeyframes : public KeyframeData {
 public:
  // `model` must outlive this object; `file` names it in messages.
  GltfKeyframes(const tinygltf::Model& model, std::string file) : model_(model), file_(std::move(file)) {}
  bool describe(int64_t index, KeyframeAccessor& out) const override;
  bool read(int64_t index, const std::string& where,
            std::vector<double>& out) const override;  // throws tsk::Error on bytes that are not there

 private:
  const tinygltf::Model& model_;
  std::string file_;
};

// Reads and checks every clip of `model` (its raw JSON `json_text`) against the loaded model;
// throws tsk::Error naming the file, the clip and /animations/i/channels/j on the first error.
struct TorqueModel;
std::vector<Clip> read_asset_clips(const tinygltf::Model& model, const std::string& json_text, const std::string& file,
                                   const TorqueModel& torque_model);

}  // namespace tsk
