// Packing a fitted model into the GLSL runtime's blob (layout: runtime_glsl/host/tsk_layout.h).
#include <torqueskin/gpu_blob.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

#include "extension/mesh_consistency.h"
#include "issues/issue_sink.h"
#include "model/cholesky_factor.h"
#include "model/pose_features.h"
#include "runtime/rest_normals.h"
#include "runtime/rest_offset_skinning.h"

namespace tsk {

namespace {

using namespace gpu;

uint32_t float_bits(double v) {
  const float f = static_cast<float>(v);
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// Appends sections in order, each 16-byte aligned, recording its offset in the header.
class Writer {
 public:
  explicit Writer(std::vector<uint32_t>& w) : w_(w) { w_.assign(kHeaderWords, 0u); }
  void begin(Section s) {
    while (w_.size() % 4) w_.push_back(0u);
    w_[kHdrSection + s] = static_cast<uint32_t>(w_.size());
  }
  void u(uint32_t v) { w_.push_back(v); }
  void f(double v) { w_.push_back(float_bits(v)); }
  void finish() {
    while (w_.size() % 4) w_.push_back(0u);
    w_[kHdrSection + kSectionCount] = static_cast<uint32_t>(w_.size());
    w_[kHdrTotalWords] = static_cast<uint32_t>(w_.size());
  }

 private:
  std::vector<uint32_t>& w_;
};

void quat_words(Writer& w, const Quat& q) {
  w.f(q.x());
  w.f(q.y());
  w.f(q.z());
  w.f(q.w());
}

// Version 5: the channels, their per-triangle lists and their deltas after the version-4 sections
// (whose table keeps its own end), so the version-4 part is laid out exactly as for one channel.
void append_channel_sections(const TorqueModel& m, uint32_t na, std::vector<uint32_t>& words) {
  auto begin = [&words](ChannelSection s) {
    while (words.size() % 4) words.push_back(0u);
    words[kHdrChannelSection + s] = static_cast<uint32_t>(words.size());
  };
  const uint32_t K = static_cast<uint32_t>(m.channels.size());
  words[kHdrChannels] = K;
  begin(kSecChannel);
  for (const TorqueChannel& c : m.channels) {
    words.push_back(float_bits(c.min));
    words.push_back(float_bits(c.max));
    for (const std::vector<double>* b : {&c.rotation_blend, &c.scale_blend})
      for (uint32_t d = 0; d < kMaxBlendCoefficients; ++d) words.push_back(d < b->size() ? float_bits((*b)[d]) : 0u);
    words.push_back(0u);
    words.push_back(0u);
  }
  // Per active triangle its (channel, delta row) entries, channels ascending: the gradient pass sums
  // them in this order, so every frame adds the same terms in the same order.
  std::vector<uint32_t> offset(na + 1, 0u), row_base(K, 0u);
  for (uint32_t k = 0; k < K; ++k) {
    for (uint32_t t : m.channels[k].triangles) ++offset[t + 1];
    if (k + 1 < K) row_base[k + 1] = row_base[k] + static_cast<uint32_t>(m.channels[k].triangles.size());
  }
  for (uint32_t t = 0; t < na; ++t) offset[t + 1] += offset[t];
  std::vector<uint32_t> entries(2ull * offset[na]);
  {
    std::vector<uint32_t> cursor(offset.begin(), offset.end() - 1);
    for (uint32_t k = 0; k < K; ++k)
      for (size_t j = 0; j < m.channels[k].triangles.size(); ++j) {
        const uint32_t e = cursor[m.channels[k].triangles[j]]++;
        entries[2 * e] = k;
        entries[2 * e + 1] = row_base[k] + static_cast<uint32_t>(j);
      }
  }
  begin(kSecTriangleChannelOffset);
  words.insert(words.end(), offset.begin(), offset.end());
  begin(kSecTriangleChannel);
  words.insert(words.end(), entries.begin(), entries.end());
  begin(kSecChannelDelta);
  for (const TorqueChannel& c : m.channels)
    for (float v : c.predictor_delta) words.push_back(float_bits(v));
  while (words.size() % 4) words.push_back(0u);
  words[kHdrChannelSection + kChannelSectionCount] = static_cast<uint32_t>(words.size());
  words[kHdrTotalWords] = static_cast<uint32_t>(words.size());
}

}  // namespace

GpuBlob pack_gpu_blob(const TorqueModel& m, const MeshGeometry& g, const Skeleton& skeleton) {
  const uint32_t nv = m.gltf_vertex_count, nw = static_cast<uint32_t>(m.welded_count());
  const uint32_t nt = static_cast<uint32_t>(m.triangles.size()), na = static_cast<uint32_t>(m.active_triangles.size());
  const uint32_t nf = static_cast<uint32_t>(m.free_count()), F = static_cast<uint32_t>(m.feature_count());
  const uint32_t nfeat = static_cast<uint32_t>(m.feature_nodes.size());
  const bool paper = m.formulation == Formulation::Paper;
  const uint32_t nframe = paper ? static_cast<uint32_t>(m.frame_nodes.size()) : 0u;
  const uint32_t nj = static_cast<uint32_t>(g.joints.size());
  auto fail = [](const std::string& what) { throw Error("GPU blob: " + what); };
  const uint32_t K = static_cast<uint32_t>(m.channels.size());
  if (K && m.formulation != Formulation::RestLinear) fail("several torque channels need the rest-linear formulation");
  if (K > kMaxChannels) fail("more than " + std::to_string(kMaxChannels) + " torque channels");
  for (const TorqueChannel& c : m.channels) {
    if (c.predictor_delta.size() != 9ull * F * c.triangles.size())
      fail("a channel's delta predictors do not match its triangles; read the model with read_tsk_extension");
    if (c.rotation_blend.size() > kMaxBlendCoefficients || c.scale_blend.size() > kMaxBlendCoefficients)
      fail("a channel's blend polynomials are above degree 3");
    for (uint32_t k : c.triangles)
      if (k >= na) fail("a channel's triangle " + std::to_string(k) + " is not an active triangle");
  }
  if (g.vertex_count() != nv)
    fail("the model was fitted on a mesh of " + std::to_string(nv) + " vertices, this mesh has " + std::to_string(g.vertex_count()) +
         "; pass the model's own rig");
  if (g.influence_offset.size() != g.vertex_count() + 1)
    fail("the mesh has no skin; the GLSL runtime needs the skinned mesh the model was fitted on");
  if (m.weld_map.size() != nv || m.rest_positions.size() != 3ull * nw || m.area.size() != na || m.rest_frame_inverse.size() != 9ull * na ||
      m.predictor_min.size() != 9ull * F * na || m.predictor_max.size() != (K ? 0ull : 9ull * F * na) ||
      m.incidence_offset.size() != nf + 1ull || m.factor_n != nf || m.factor_perm.size() != nf || m.factor_col_ptr.size() != nf + 1ull ||
      m.feature_rest_rotation.size() != nfeat || (paper && m.triangle_frame.size() != na))
    fail("the model's arrays are inconsistent (welded " + std::to_string(nw) + ", active " + std::to_string(na) + ", free " +
         std::to_string(nf) + "); read it with read_tsk_extension, which validates them");
  // A mesh rewritten after the fit (another tool's reorder, weld or quantization) is refused as the
  // loader refuses it: an engine may pack a model with a mesh it loaded itself.
  ThrowingSink stale("GPU blob");
  check_extension_against_mesh(m, g, skeleton, "the model", stale);
  if (m.rotation_blend.size() > kMaxBlendCoefficients || m.scale_blend.size() > kMaxBlendCoefficients)
    fail("blend polynomials above degree 3 do not fit the header");
  for (uint32_t r : m.representative)
    if (r >= nv) fail("representative vertex " + std::to_string(r) + " is out of range");
  for (uint32_t w : m.weld_map)
    if (w >= nw) fail("weld map entry " + std::to_string(w) + " is out of range");
  if (na >= (1u << 30)) fail("too many active triangles for the packed incidence (2^30)");

  std::vector<int32_t> free_index(nw, -1);
  for (uint32_t f = 0; f < nf; ++f) free_index[m.free_vertices[f]] = static_cast<int32_t>(f);

  GpuBlob blob;
  std::vector<uint32_t>& words = blob.words;
  Writer w(words);

  // Rotations: feature rest rotations and (paper) rest world rotations of the frame nodes.
  w.begin(kSecFeatureRest);
  for (const Quat& q : m.feature_rest_rotation) quat_words(w, q.normalized());
  w.begin(kSecBind);
  for (uint32_t v = 0; v < nw; ++v) {
    const Vec3& p = g.positions[m.representative[v]];
    w.f(p.x());
    w.f(p.y());
    w.f(p.z());
    w.f(1.0);
  }
  uint32_t influences = 0;
  w.begin(kSecInfluenceOffset);
  for (uint32_t v = 0; v < nw; ++v) {
    w.u(influences);
    const uint32_t r = m.representative[v];
    influences += g.influence_offset[r + 1] - g.influence_offset[r];
  }
  w.u(influences);
  w.begin(kSecInfluence);
  for (uint32_t v = 0; v < nw; ++v) {
    const uint32_t r = m.representative[v];
    for (uint32_t i = g.influence_offset[r]; i < g.influence_offset[r + 1]; ++i) {
      w.u(g.influence_joint[i]);
      w.f(g.influence_weight[i]);
    }
  }
  w.begin(kSecRest);
  for (uint32_t v = 0; v < nw; ++v) {
    for (int c = 0; c < 3; ++c) w.u(float_bits(m.rest_positions[3 * v + c]));
    w.f(0.0);
  }
  w.begin(kSecTriangle);
  for (const Triangle& t : m.triangles) {
    uint32_t mask = 0;
    for (int c = 0; c < 3; ++c) {
      if (t[c] >= nw) fail("triangle vertex " + std::to_string(t[c]) + " is out of range");
      if (free_index[t[c]] >= 0) mask |= 1u << c;
    }
    w.u(t[0]);
    w.u(t[1]);
    w.u(t[2]);
    w.u(mask);
  }
  w.begin(kSecActive);
  for (uint32_t k : m.active_triangles) w.u(k);
  w.begin(kSecArea);
  for (float a : m.area) w.f(a);
  w.begin(kSecRestFrameInverse);
  for (float v : m.rest_frame_inverse) w.f(v);
  w.begin(kSecPredictorMin);
  for (float v : m.predictor_min) w.f(v);
  w.begin(kSecPredictorMax);
  for (float v : m.predictor_max) w.f(v);
  w.begin(kSecTriangleFrame);
  if (paper)
    for (uint16_t i : m.triangle_frame) w.u(i);

  // The solve, in factor order i: z_i = b[perm[i]].
  w.begin(kSecSolveFree);
  for (uint32_t i = 0; i < nf; ++i) w.u(m.factor_perm[i]);
  w.begin(kSecSolveVertex);
  for (uint32_t i = 0; i < nf; ++i) w.u(m.free_vertices[m.factor_perm[i]]);
  w.begin(kSecIncidenceOffset);
  for (uint32_t o : m.incidence_offset) w.u(o);
  w.begin(kSecIncidence);
  for (size_t e = 0; e < m.incidence_triangle.size(); ++e) w.u(m.incidence_triangle[e] << 2 | m.incidence_corner[e]);

  const std::vector<uint32_t>& cp = m.factor_col_ptr;
  const std::vector<uint32_t>& ri = m.factor_row_index;
  const std::vector<float>& lv = m.factor_values;
  if (nf && (cp[nf] != ri.size() || lv.size() != ri.size())) fail("the factor's arrays are inconsistent");
  // Rows of the strictly-lower factor (CSR): columns come out ascending because columns are walked in order.
  std::vector<uint32_t> row_count(nf + 1, 0u);
  for (uint32_t j = 0; j < nf; ++j) {
    if (cp[j] >= cp[j + 1] || ri[cp[j]] != j) fail("factor column " + std::to_string(j) + " does not start with its diagonal");
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) {
      if (ri[p] <= j || ri[p] >= nf) fail("factor column " + std::to_string(j) + " has an out-of-order row");
      ++row_count[ri[p] + 1];
    }
  }
  for (uint32_t i = 0; i < nf; ++i) row_count[i + 1] += row_count[i];
  const uint32_t off_diagonal = nf ? cp[nf] - nf : 0u;
  std::vector<uint32_t> row_col(off_diagonal), row_val(off_diagonal);
  {
    std::vector<uint32_t> cursor(row_count.begin(), row_count.end() - 1);
    for (uint32_t j = 0; j < nf; ++j)
      for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) {
        const uint32_t q = cursor[ri[p]]++;
        row_col[q] = j;
        row_val[q] = float_bits(lv[p]);
      }
  }
  // Forward levels: row i waits for every j with L_ij ≠ 0; backward: column j waits for every such i.
  const SolveLevels levels = solve_levels(nf, cp, ri);
  const std::vector<uint32_t>& fptr = levels.forward_ptr;
  const std::vector<uint32_t>& frows = levels.forward_rows;
  const std::vector<uint32_t>& bptr = levels.backward_ptr;
  const std::vector<uint32_t>& brows = levels.backward_rows;
  const uint32_t flevels = levels.forward_levels(), blevels = levels.backward_levels();

  w.begin(kSecForwardPtr);
  for (uint32_t v : row_count) w.u(v);
  w.begin(kSecForward);
  for (uint32_t q = 0; q < off_diagonal; ++q) {
    w.u(row_col[q]);
    w.u(row_val[q]);
  }
  w.begin(kSecDiagonal);
  for (uint32_t j = 0; j < nf; ++j) w.f(lv[cp[j]]);
  w.begin(kSecForwardLevelPtr);
  for (uint32_t v : fptr) w.u(v);
  w.begin(kSecForwardLevelRows);
  for (uint32_t v : frows) w.u(v);
  w.begin(kSecBackwardPtr);
  for (uint32_t j = 0; j <= nf; ++j) w.u(nf ? cp[j] - j : 0u);  // strictly-lower entries only
  w.begin(kSecBackward);
  for (uint32_t j = 0; j < nf; ++j)
    for (uint32_t p = cp[j] + 1; p < cp[j + 1]; ++p) {
      w.u(ri[p]);
      w.u(float_bits(lv[p]));
    }
  w.begin(kSecBackwardLevelPtr);
  for (uint32_t v : bptr) w.u(v);
  w.begin(kSecBackwardLevelRows);
  for (uint32_t v : brows) w.u(v);

  // One-ring of every welded vertex; a triangle listed once per corner it has there (as the CPU adds it).
  std::vector<uint32_t> ring_offset(nw + 1, 0u);
  for (const Triangle& t : m.triangles)
    for (uint32_t v : t) ++ring_offset[v + 1];
  for (uint32_t v = 0; v < nw; ++v) ring_offset[v + 1] += ring_offset[v];
  std::vector<uint32_t> ring(ring_offset[nw]);
  {
    std::vector<uint32_t> cursor(ring_offset.begin(), ring_offset.end() - 1);
    for (uint32_t k = 0; k < nt; ++k)
      for (uint32_t v : m.triangles[k]) ring[cursor[v]++] = k;
  }
  w.begin(kSecRingOffset);
  for (uint32_t v : ring_offset) w.u(v);
  w.begin(kSecRing);
  for (uint32_t v : ring) w.u(v);
  w.begin(kSecWeldMap);
  for (uint32_t v : m.weld_map) w.u(v);
  w.begin(kSecRestNormal);
  for (const Vec3& n : rest_normals(m, g)) {
    for (int c = 0; c < 3; ++c) w.f(n[c]);
    w.f(0.0);
  }
  // Rest formulation: per factor position, L_v(rest)⁻¹ of its vertex (fixed by the rig: the shaders
  // only blend L_v(q)), as 3 columns.
  w.begin(kSecRestSkinInverse);
  if (rest_space(m.formulation)) {
    if (skeleton.size() != skeleton.rest_local.size() || g.inverse_bind.size() != g.joints.size())
      fail("the skeleton does not match the rig; pass the asset's own skeleton");
    for (int j : g.joints)
      if (j < 0 || static_cast<size_t>(j) >= skeleton.size()) fail("skin joint node " + std::to_string(j) + " is not in the skeleton");
    const std::vector<Mat4> rest_joint = rest_joint_matrices(g, skeleton);
    for (uint32_t i = 0; i < nf; ++i) {
      const uint32_t source = m.representative[m.free_vertices[m.factor_perm[i]]];
      Mat3 inverse;
      if (!rest_skinning_inverse_of(g, rest_joint, source, inverse))
        fail("glTF vertex " + std::to_string(source) +
             " (free) has a singular skinning matrix at the rest pose; fix its skin and fit again");
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) w.f(inverse(r, c));
        w.f(0.0);
      }
    }
  }
  w.finish();
  if (K) append_channel_sections(m, na, words);

  // Header.
  words[kHdrMagic] = kMagic;
  words[kHdrVersion] = K ? kVersionChannels : kVersion;
  words[kHdrFormulation] = paper ? 1u : m.formulation == Formulation::Rest ? 2u : m.formulation == Formulation::RestLinear ? 3u : 0u;
  words[kHdrGltfVertices] = nv;
  words[kHdrWelded] = nw;
  words[kHdrTriangles] = nt;
  words[kHdrActive] = na;
  words[kHdrFree] = nf;
  words[kHdrFeatureNodes] = nfeat;
  words[kHdrFeatureCount] = F;
  words[kHdrFrameNodes] = nframe;
  words[kHdrJoints] = nj;
  words[kHdrForwardLevels] = flevels;
  words[kHdrBackwardLevels] = blevels;
  words[kHdrInfluences] = influences;
  words[kHdrFactorOffDiagonal] = off_diagonal;
  words[kHdrRingEntries] = ring_offset[nw];
  words[kHdrTorqueMin] = float_bits(m.torque_min);
  words[kHdrTorqueMax] = float_bits(m.torque_max);
  for (size_t c = 0; c < m.rotation_blend.size(); ++c) words[kHdrRotationBlend + c] = float_bits(m.rotation_blend[c]);
  for (size_t c = 0; c < m.scale_blend.size(); ++c) words[kHdrScaleBlend + c] = float_bits(m.scale_blend[c]);
  uint32_t work = 0;
  words[kHdrWorkFeatures] = work;
  work += 1 + (F + 3) / 4;
  words[kHdrWorkFrames] = work;
  work += 3 * nframe;
  words[kHdrWorkPositions] = work;
  work += nw;
  words[kHdrWorkGradients] = work;
  work += 3 * na;
  words[kHdrWorkSolve] = work;
  work += nf;
  words[kHdrWorkLbs] = work;
  work += nw;
  words[kHdrWorkVec4s] = work;
  uint32_t frame = 0;
  words[kHdrInTorque] = frame;
  frame += K ? K : 1u;
  words[kHdrInJoints] = frame;
  frame += 3 * nj;
  words[kHdrInFeatures] = frame;
  frame += nfeat;
  words[kHdrInNodes] = frame;
  frame += nframe;
  words[kHdrInVec4s] = frame;
  return blob;
}

void gpu_frame_input(const GpuBlob& blob, const TorqueModel& m, const MeshGeometry& g, const Skeleton& s, const Mat4* local, double torque,
                     GpuFrameScratch& scratch, float* frame) {
  gpu_frame_input(blob, m, g, s, local, &torque, 1, scratch, frame);
}

void gpu_frame_input(const GpuBlob& blob, const TorqueModel& m, const MeshGeometry& g, const Skeleton& s, const Mat4* local,
                     const double* torques, size_t count, GpuFrameScratch& scratch, float* frame) {
  if (count != m.channel_count() || blob.words[kHdrChannels] != m.channels.size())
    throw Error("GPU frame: the model has " + std::to_string(m.channel_count()) + " torque channel(s), " + std::to_string(count) +
                " torques were given");
  std::vector<Mat4>& world = scratch.world;
  world.resize(s.size());
  compute_world(s, local, world.data());
  std::fill(frame, frame + 4 * blob.header(gpu::kHdrInVec4s), 0.0f);
  if (m.several_channels())
    channel_frame(blob.words.data(), torques, frame + 4 * blob.header(gpu::kHdrInTorque));
  else
    frame[4 * blob.header(gpu::kHdrInTorque)] = static_cast<float>(torques[0]);
  float* jm = frame + 4 * blob.header(gpu::kHdrInJoints);
  for (size_t j = 0; j < g.joints.size(); ++j) {
    const Mat4 mj = world[g.joints[j]] * g.inverse_bind[j];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) jm[12 * j + 4 * r + c] = static_cast<float>(mj(r, c));
  }
  auto put_quat = [](float* out, const Quat& q) {
    out[0] = static_cast<float>(q.x());
    out[1] = static_cast<float>(q.y());
    out[2] = static_cast<float>(q.z());
    out[3] = static_cast<float>(q.w());
  };
  float* fq = frame + 4 * blob.header(gpu::kHdrInFeatures);
  for (size_t j = 0; j < m.feature_nodes.size(); ++j) put_quat(fq + 4 * j, Quat(rotation_part(local[m.feature_nodes[j]])));
  // Paper formulation: the frame of node n is R_world(n) · R_rest_world(n)ᵀ (as the CPU evaluator forms it).
  if (blob.header(gpu::kHdrFrameNodes)) {
    compute_world(s, s.rest_local, scratch.rest_world);
    float* nq = frame + 4 * blob.header(gpu::kHdrInNodes);
    for (size_t i = 0; i < m.frame_nodes.size(); ++i) {
      const int n = m.frame_nodes[i];
      const Quat q = n < 0 ? Quat::Identity() : Quat(frame_rotation(world[n], rotation_part(scratch.rest_world[n])));
      put_quat(nq + 4 * i, q);
    }
  }
}

}  // namespace tsk
