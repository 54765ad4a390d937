// Anchor selection for the Poisson reconstruction (Wang 2007 §5; docs/method.md §8 change 1): vertices
// whose linear-blend-skinning error over the training examples is small are fixed to their LBS
// positions and eliminated from the solve. A threshold relative to the largest error works; a
// fixed share of the vertices does not.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <vector>

namespace tsk {

// lbs_error: per welded vertex, the largest squared LBS error over the training examples.
// triangles: welded triangles. Returns per vertex 1 = anchor, 0 = free.
// A vertex is an anchor when lbs_error <= threshold_relative · max(lbs_error). Afterwards every
// connected component of the mesh (over triangles) keeps at least `min_anchors_per_component`
// anchors (the component's lowest-error vertices are added), so the reduced system is SPD.
// Vertices referenced by no triangle are anchors.
std::vector<uint8_t> select_anchors(const std::vector<double>& lbs_error, const std::vector<std::array<uint32_t, 3>>& triangles,
                                    double threshold_relative, int min_anchors_per_component = 3);

// Grows the free set by `rings` rings of neighbours (the free region's border needs room to blend
// into the anchored surface): each ring frees every vertex of every triangle that has a free vertex.
// Modifies `anchor` in place. A component whose anchors would all be freed keeps the ones it had
// (the reduced system must stay SPD): the check is per ring, so such a component keeps the anchors
// left after its last ring that still had some, and grows no further. Vertices referenced by no
// triangle are left as they are.
void dilate_free_region(std::vector<uint8_t>& anchor, const std::vector<std::array<uint32_t, 3>>& triangles, int rings);

}  // namespace tsk
