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

  // copy_offset / copy_vertex: per welded vertex, its glTF vertices (CSR). active_slots: face slots
  // kept for the active triangles (at least their count; the triangle kernel's lbs_face_rows()).
  NormalCorrection(const TorqueModel& model, const std::vector<uint32_t>& copy_offset, const std::vector<uint32_t>& copy_vertex,
                   size_t active_slots);

  // Where the triangle kernel writes the active triangles' LBS face normals (row k at
  // lbs_face_slots() + kFaceStride · k, for k < active_slots) before run(..., true, ...).
  static constexpr size_t kFaceStride = 8;
  float* lbs_face_slots() { return faces_.data() + 4; }

  // The welded vertices whose LBS positions run() reads (ascending).
  const std::vector<uint32_t>& near_vertices() const { return near_vertex_; }

  // y: the final welded positions as packed rows (x, y, z, 0); y_lbs: their LBS positions, the same
  // way (read at near vertices, and only when !lbs_faces_given); lbs_faces_given: the kernel wrote the
  // LBS faces into lbs_face_slots(), else they come from y_lbs; normals: 3 floats per glTF vertex,
  // the LBS normals M_w N_v on entry (at near vertices of any length: only their direction counts).
  // Allocation-free.
  void run(const float* y, const float* y_lbs, bool lbs_faces_given, float* normals);

 private:
  const TorqueModel& model_;
  std::vector<uint32_t> border_triangle_;  // triangles with a near corner but no free one, ascending
  // Faces: the active triangles, then the border ones, with their corners (welded, 3 each); slots
  // in faces_: active k at k, border i at active_slots_ + i.
  size_t active_slots_ = 0;
  std::vector<uint32_t> face_corner_;
  std::vector<uint32_t> ring_offset_, ring_face_;  // per near vertex, its faces' slots, ascending (CSR)
  std::vector<uint32_t> near_vertex_;              // ascending
  std::vector<uint32_t> near_slot_;                // per welded vertex: its index in near_vertex_ (near ones)
  std::vector<uint32_t> copy_vertex_;              // glTF copies of the near vertices, padded to whole lanes
  std::vector<uint32_t> copy_near_;                // their near vertex index
  size_t copies_ = 0;                              // real entries of copy_vertex_
  // Scratch: per face slot its final and LBS normal, per near vertex its sums B, A, as packed rows.
  std::vector<float> faces_;  // [slot][kFaceStride]: final x y z 0, LBS x y z 0
  std::vector<float> sums_;   // [near][8]: B x y z 0, A x y z 0
};

}  // namespace tsk
