// The training data of a fit, loaded from a manifest: the rig (skinned mesh, skeleton, welded
// surface, rest shape) and every example's pose, shape and LBS shape on the welded vertices.
// `fit` and `eval` both start from this.
#pragma once
#include <torqueskin/types.h>

#include <string>
#include <vector>

#include "io/manifest.h"
#include "model/blend_polynomial.h"
#include "mesh/weld.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tinygltf {
class Model;
}

namespace tsk {

struct Example {
  std::string file;
  double torque = 0.0;
  std::vector<Mat4> local;      // per rig node: the example pose (rest where the example lacks the node)
  std::vector<Vec3> shape;      // per welded vertex: the example's world-space positions
  std::vector<Vec3> lbs;        // per welded vertex: linear blend skinning at the example pose
};

struct ExampleSet {
  Manifest manifest;
  Skeleton skeleton;
  MeshGeometry rig;                 // the skinned mesh, per glTF vertex
  WeldedMesh weld;
  std::vector<Triangle> triangles;  // welded, degenerate (zero rest area) ones removed
  std::vector<Vec3> bind;           // per welded vertex: bind-space position (LBS input)
  std::vector<Vec3> rest;           // per welded vertex: the rest shape (LBS at the rest pose)
  int torque_node = -1;
  double torque_min = 0.0, torque_max = 1.0;
  std::vector<Example> examples;
  std::vector<std::string> warnings;

  // Normalised torque τ̂ of example i.
  double tau_hat(size_t i) const { return normalized_torque(examples[i].torque, torque_min, torque_max); }
  double limb_length() const;  // rest bounding-box diagonal, the length scale for reported errors
};

// Loads everything. Throws tsk::Error naming the file and what is wrong (missing file, joint not
// found, vertex count mismatch, NaN positions, no example at the minimum or maximum torque, ...).
// With require_extremes false (held-out sets), examples need not sit at the torque range's ends.
ExampleSet load_example_set(const std::string& manifest_path, bool require_extremes = true);

// LBS of the welded vertices at the given local transforms (per rig node). Allocation happens in `out`.
void skin_welded(const ExampleSet& set, const std::vector<Mat4>& local, std::vector<Vec3>& out);

}  // namespace tsk
