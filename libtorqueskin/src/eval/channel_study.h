// The several-channel evaluation (docs/method.md §13; public: <torqueskin/eval.h>): a model fitted on
// every training example, measured on a held-out set (or in-sample), beside pose-space correctives with
// every channel's torque as an input and plain LBS; and each channel's separability: at every test
// pose, the channel alone at its maximum against every channel at its minimum moves the surface by
// `peak` at most, and by `outside` at most on the welded vertices its triangles do not touch.
#pragma once
#include <torqueskin/eval.h>
