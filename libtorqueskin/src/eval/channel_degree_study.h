// Public: <torqueskin/eval.h>.
#pragma once
#include <torqueskin/eval.h>
