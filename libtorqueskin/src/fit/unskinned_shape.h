// The rest formulation's regression target (docs/method.md §9): an example's shape with plain
// skinning taken out, u_v = x̂_v + K_v(q)⁻¹ (y_v − LBS_v(q)), so that what the predictors learn is the
// muscle's offset in rest space and not the pose-dependent part that blended skin weights add.
#pragma once
#include <torqueskin/examples.h>
#include <torqueskin/types.h>

#include <vector>

namespace tsk {

// Per welded vertex, L_v(rest)⁻¹ (model/vertex_skinning.h) from the rig's skin at its rest pose.
// Throws tsk::Error naming the rig and the glTF vertex whose skinning matrix is singular.
std::vector<Mat3> rest_skinning_inverse(const ExampleSet& set);

// u for example `e` (one Vec3 per welded vertex), about `rest` (x̂: the float-rounded rest shape the
// asset stores, so fit and run time share it). Throws tsk::Error naming the example file and the glTF
// vertex when its skinning matrix at the example pose is singular.
std::vector<Vec3> unskinned_shape(const ExampleSet& set, const Example& e, const std::vector<Vec3>& rest,
                                  const std::vector<Mat3>& rest_inverse);

}  // namespace tsk
