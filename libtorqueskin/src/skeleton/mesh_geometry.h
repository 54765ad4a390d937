// Moved to the public API: <torqueskin/mesh_geometry.h>.
#pragma once
#include <torqueskin/mesh_geometry.h>
