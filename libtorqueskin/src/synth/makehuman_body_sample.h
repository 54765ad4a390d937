// `synth makehuman --body`: public, <torqueskin/synth.h> (section 4).
#pragma once
#include <torqueskin/synth.h>
