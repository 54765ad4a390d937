// The paired t-test and Holm's adjustment: public, <torqueskin/stats.h>.
#pragma once
#include <torqueskin/stats.h>
