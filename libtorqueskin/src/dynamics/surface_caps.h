// Caps the open boundary loops of a triangle surface (the cut ends of a limb tube, a neck hole) with a
// fan from each loop's centroid, so that the divergence theorem gives the enclosed volume.
#pragma once
#include <torqueskin/dynamics.h>

#include <string>

namespace tsk::dynamics {

// Appends one vertex per boundary loop (its centroid, skin weights the loop's mean) and the fan
// triangles, oriented like the surface. Returns the number of loops capped. Throws tsk::Error naming
// `what` when an edge is used twice in the same direction or a boundary vertex starts two boundary
// edges (the surface is not an oriented manifold, so its volume is undefined).
size_t cap_boundary_loops(SkinnedSurface& surface, const std::string& what);

}  // namespace tsk::dynamics
