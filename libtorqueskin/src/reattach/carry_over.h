// The model carried over to a rewritten mesh (`torqueskin reattach`): the same welded surface (welded
// vertex indices, free set, predictors, blend polynomials kept), keyed to the new glTF vertices and
// the new triangle order, with the rest geometry recomputed from the new mesh.
#pragma once
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/model.h>

#include <cstdint>
#include <vector>

namespace tsk {

struct SurfaceCorrespondence {
  std::vector<uint32_t> weld_map;        // per new glTF vertex: its welded vertex (the model's numbering)
  std::vector<uint32_t> representative;  // per welded vertex: a new glTF vertex welded to it
  std::vector<Triangle> triangles;       // the new mesh's welded triangles, in its order (T of them)
  std::vector<uint32_t> model_triangle;  // per new triangle: the model triangle it is (a permutation of 0..T−1)
  std::vector<Vec3> rest;                // per welded vertex: the new representative skinned at the new rest pose
};

// Rebuilds weldMap, representatives, triangles and restPositions (float32 of `rest`), then what
// depends on the rest shape: the Poisson system on the same free vertices (active triangles in the new
// order, areas, incidences, factor) and the inverse rest frames; each active triangle's predictors
// (and paper frame) follow it to its new index. Node indices are left to the caller. Throws
// tsk::Error when the new rest shape cannot be factored (a triangle collapsed by quantization).
TorqueModel carry_over_model(const TorqueModel& model, const SurfaceCorrespondence& s);

}  // namespace tsk
