// Moved to the public API: <torqueskin/fitted_asset.h>.
#pragma once
#include <torqueskin/fitted_asset.h>
