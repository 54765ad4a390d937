// Two-way ANOVA: public, <torqueskin/stats.h>.
#pragma once
#include <torqueskin/stats.h>
