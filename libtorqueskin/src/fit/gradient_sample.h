// Per active triangle and training example: the regression target of the predictors (docs/method.md
// §2–3): the axis-angle of the gradient's rotation and its packed symmetric scale/shear.
#pragma once
#include <torqueskin/types.h>

namespace tsk {

struct GradientSample {
  Vec3 r;
  Vec6 s;
};

}  // namespace tsk
