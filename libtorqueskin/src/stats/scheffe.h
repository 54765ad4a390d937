// Scheffé post hoc tests: public, <torqueskin/stats.h>.
#pragma once
#include <torqueskin/stats.h>
