// Moved to the public API: <torqueskin/skeleton.h>.
#pragma once
#include <torqueskin/skeleton.h>
