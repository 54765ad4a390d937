// The normals step (schemas/README.md, Evaluation step 9) for the vertices whose one-ring holds a
// free vertex ("near": the corners of active triangles): their LBS normals m_v, already written by the
// skinning pass, are turned by the smallest rotation taking the ring's LBS normal sum A to its final
// normal sum B. Everywhere else A = B and the LBS normal is the answer, so nothing else is touched.
//
// Three passes: the face normals of the triangles with a near corner, from the float positions; per
// near vertex, its ring's sums gathered from them (the spec's sums, in another order of addition);
// then per glTF copy of a near vertex, eight at a time in float32 lanes, the rotation as the
// unnormalised quaternion (|A||B| + A·B, A × B) and the rotated, renormalised normal.
#pragma once
#include <torqueskin/model.h>

#include <vector>

namespace tsk {

class NormalCorrection {
 public:
  static constexpr int kLanes = 8;

  // copy_offset / copy_vertex: per welded vertex, its glTF vertices (CSR).
  NormalCorrection(const TorqueModel& model, const std::vector<uint32_t>& copy_offset, const std::vector<uint32_t>& copy_vertex);

  // The welded vertices whose LBS positions run() reads (ascending).
  const std::vector<uint32_t>& near_vertices() const { return near_vertex_; }

  // y: the final welded positions as packed rows (x, y, z, 0); y_lbs: their LBS positions, the same
  // way (read at near vertices, and only when lbs_face is null); lbs_face: the triangle kernel's LBS
  // face normals (packed rows, triangle_kernel.h), or null to compute them from y_lbs; normals: 3
  // floats per glTF vertex, the LBS normals on entry. Allocation-free.
  void run(const float* y, const float* y_lbs, const float* lbs_face, float* normals);

 private:
  const TorqueModel& model_;
  std::vector<uint32_t> border_triangle_;  // triangles with a near corner but no free one, ascending
  // Faces: the active triangles, then the border ones, with their corners (welded, 3 each).
  size_t face_count_ = 0;
  std::vector<uint32_t> face_corner_;
  // Per near vertex, in the order visited (ring_slot_: by ring size), its faces, ascending (CSR).
  std::vector<uint32_t> ring_slot_, ring_offset_, ring_face_;
  std::vector<uint32_t> near_vertex_;     // ascending
  std::vector<uint32_t> near_slot_;      // per welded vertex: its index in near_vertex_ (near ones)
  std::vector<uint32_t> copy_vertex_;    // glTF copies of the near vertices, padded to whole lanes
  std::vector<uint32_t> copy_near_;      // their near vertex index
  size_t copies_ = 0;                    // real entries of copy_vertex_
  // Scratch: per face its final and LBS normal, per near vertex its sums B, A, as packed rows.
  std::vector<float> final_face_, lbs_face_;  // [face][4]: x y z 0
  std::vector<float> sums_;       // [near][8]: B x y z 0, A x y z 0
};

}  // namespace tsk
