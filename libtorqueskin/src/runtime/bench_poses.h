// The benchmark animation: public, <torqueskin/bench.h>.
#pragma once
#include <torqueskin/bench.h>
