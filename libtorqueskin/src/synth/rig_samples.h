// `synth --from RIG`: public, <torqueskin/synth.h>.
#pragma once
#include <torqueskin/synth.h>
