// The training data of a fit (public: <torqueskin/examples.h>), and the private helper the fit and
// the evaluation share: LBS of the welded vertices. Poses read from a loaded glTF: skeleton/pose.h.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>
#include <torqueskin/types.h>

#include <string>
#include <vector>

#include "io/manifest.h"
#include "mesh/weld.h"
#include "skeleton/pose.h"

namespace tsk {

// LBS of the welded vertices at the given local transforms (per rig node). Allocation happens in `out`.
void skin_welded(const ExampleSet& set, const std::vector<Mat4>& local, std::vector<Vec3>& out);

// Throws naming `file` and the matrix when a skin joint's inverse-bind matrix is singular (zero or
// degenerate): every vertex it carries collapses at rest, and no fit recovers it. Fit's rule for its
// rig, which synth --from applies too (its examples are made to be fitted).
void refuse_singular_inverse_binds(const MeshGeometry& rig, const Skeleton& skeleton, const std::string& file);

}  // namespace tsk
