// The KHR_animation_pointer pointers torqueskin acts on: a node's TRS or morph weights, a mesh's
// default morph weights, and the torque of the TSK_torque_skinning extension, in the two forms of
// schemas/README.md "Animating the torque" (`.../torque/value` for layout version 1,
// `.../torques/K/value` for layout version 2). One parser, shared by the loader (sample_clip) and lint.
#pragma once
#include <string>

namespace tsk {

enum class PointerKind {
  NodeTranslation,
  NodeRotation,
  NodeScale,
  NodeWeights,
  MeshWeights,  // /meshes/M/weights: the mesh's default morph weights
  Torque,       // /nodes/N/extensions/TSK_torque_skinning/torque/value or .../torques/K/value
  Other,        // any other property (a material, a light, another extension): not torqueskin's concern
  Malformed,    // not a JSON pointer, or a TSK_torque_skinning pointer of neither form
};

struct AnimationPointer {
  PointerKind kind = PointerKind::Malformed;
  long long index = -1;    // the node (or, for MeshWeights, the mesh) it names
  long long channel = -1;  // Torque: K of `torques/K/value`; −1 for the one-channel form `torque/value`
  std::string problem;     // Malformed: what is wrong, as a phrase
};

// Syntax only: whether the named node, mesh or channel exists is the caller's check.
AnimationPointer parse_animation_pointer(const std::string& pointer);

}  // namespace tsk
