#include <torqueskin/evaluate.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>

#include "model/blend_polynomial.h"
#include "model/cholesky_factor.h"
#include "model/pose_features.h"
#include "runtime/normal_correction.h"
#include "runtime/packed_row.h"
#include "runtime/packed_solve.h"
#include "runtime/predictor_basis.h"
#include "runtime/rest_normals.h"
#include "runtime/rest_offset_skinning.h"
#include "runtime/skin_stream.h"
#include "runtime/triangle_kernel.h"
#include "util/group_by_key.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

struct Evaluator::Impl {
  const TorqueModel& model;
  const MeshGeometry& rig;
  const Skeleton& skeleton;
  CholeskyFactor<float> factor;
  std::vector<Vec3> rest;  // x̂, welded
  // Both predictor sets in their shared low-rank bases (predictor_basis.h), and the per-triangle step.
  PredictorBasis basis_min, basis_max;
  std::unique_ptr<TriangleKernel> kernel;
  // Several channels (model.h TorqueChannel): the kernel above runs the base predictor A (f = 0), and
  // each channel's delta B_k runs as a kernel of its own triangles with the base set empty, so its
  // rows come out as f_k · B_k x and its shares add to the same right-hand side (the rest-linear
  // gradient is linear in the rows).
  struct ChannelKernel {
    TorqueModel triangles;  // the channel's triangles as a model of their own (what TriangleKernel reads)
    PredictorBasis none, basis;
    std::unique_ptr<TriangleKernel> kernel;
    std::vector<double> z;
  };
  std::vector<ChannelKernel> channel_kernels;
  std::vector<Mat3> rest_world_rotation;  // paper formulation frames
  // Right-hand side (poisson.h's b_f, regrouped): each active triangle k adds D_k·a_k(2x̂_c − x̂_o1 − x̂_o2)
  // to the row of the free vertex at its corner c (the kernel does that); the anchors next to a free
  // vertex add Σ a_k y_o, merged per (free vertex, anchor) into anchor_weight. Per factor row.
  std::vector<uint32_t> anchor_offset, anchor_vertex;
  std::vector<float> anchor_weight;
  // Rest formulation: the anchors sit at x̂, so their terms are the same every frame (packed rows in
  // factor order, summed as the per-frame loop sums them); the solved rest-space positions are then
  // skinned as offsets (rest_offset_skinning.h; timed as part of the scatter).
  std::vector<float> anchor_rest_rhs;
  std::unique_ptr<RestOffsetSkinning> rest_offset;
  std::vector<double> free_linear_part;  // this frame's L_v(q) per free vertex (skin_stream.h), rest only
  // Per factor row: its welded vertex and that vertex's first glTF copy; the seams' other copies.
  std::vector<uint32_t> row_vertex, row_copy, extra_copy_row, extra_copy;
  // Scratch, sized once.
  std::vector<Mat4> world, joint;
  // Welded positions as packed rows (x, y, z, 0), the layout every later step reads: LBS, then the
  // solve's result at the free vertices; y_lbs keeps the LBS rows of the near vertices (normals step).
  std::vector<float> y, y_lbs;
  std::vector<Vec3> y_out;  // welded_positions(), converted when asked
  bool y_out_stale = true;
  bool timing = false;
  EvaluatorStageTimes times;
  std::vector<double> x, zmin, zmax;
  std::unique_ptr<PackedSolver> solver;
  std::vector<float> packed;  // 4 floats per free vertex in factor order: b, then the solution (+ scratch)
  std::vector<Mat3> frame;
  // Normals (schemas/README.md step 9): every glTF vertex gets its LBS normal m_v = M_w N_v; the
  // vertices whose one-ring holds a free vertex ("near": the corners of active triangles) then turn it
  // by the smallest rotation taking the ring's LBS normal to its final one. Elsewhere the two rings
  // coincide and the LBS normal is the answer, so only the near rings are summed.
  std::vector<Vec3> rest_normal;                   // N_v per glTF vertex (bind space)
  std::vector<uint32_t> copy_offset, copy_vertex;  // per welded vertex: its glTF vertices
  std::unique_ptr<NormalCorrection> normal_correction;
  SkinStream welded_stream, lbs_stream, lbs_welded_stream;  // skin_stream.h

  Impl(const TorqueModel& m, const MeshGeometry& g, const Skeleton& s) : model(m), rig(g), skeleton(s) {
    if (g.vertex_count() != m.gltf_vertex_count)
      throw Error("the model was fitted on a mesh of " + std::to_string(m.gltf_vertex_count) + " vertices, this mesh has " +
                  std::to_string(g.vertex_count()));
    const size_t nw = m.welded_count();
    rest.resize(nw);
    for (size_t v = 0; v < nw; ++v) rest[v] = Vec3(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
    factor = stored_factor(m);
    const size_t na = m.active_triangles.size();
    const int F = m.feature_count();
    basis_min = derive_predictor_basis(m.predictor_min, na, F);
    basis_max = m.several_channels() ? empty_basis(F) : derive_predictor_basis(m.predictor_max, na, F);
    std::vector<int32_t> rhs_row(nw, -1);  // a free vertex's row: its position in the factor order
    for (uint32_t i = 0; i < m.factor_n; ++i) rhs_row[m.free_vertices[m.factor_perm[i]]] = static_cast<int32_t>(i);
    kernel = std::make_unique<TriangleKernel>(m, basis_min, basis_max, rest, rhs_row);
    for (const TorqueChannel& c : m.channels) build_channel_kernel(c, rest, rhs_row);
    zmin.resize(basis_min.rank);
    zmax.resize(basis_max.rank);
    build_rhs_gather();
    std::vector<Mat4> rest_world;
    compute_world(s, s.rest_local, rest_world);
    rest_world_rotation.resize(rest_world.size());
    for (size_t n = 0; n < rest_world.size(); ++n) rest_world_rotation[n] = rotation_part(rest_world[n]);
    world.resize(s.size());
    joint.resize(g.joints.size());
    y.resize(4 * nw);
    y_lbs.resize(4 * nw);
    x.resize(m.feature_count());
    solver = std::make_unique<PackedSolver>(factor);
    packed.resize(4 * kernel->rhs_rows());  // the free vertices' rows and the kernel's scratch row
    frame.resize(m.frame_nodes.size());
    build_vertex_maps();
    if (rest_space(m.formulation)) {
      std::vector<float> rest_rows(4 * nw, 0.f);
      for (size_t v = 0; v < nw; ++v)
        for (int c = 0; c < 3; ++c) rest_rows[4 * v + c] = m.rest_positions[3 * v + c];
      anchor_rest_rhs.resize(4 * static_cast<size_t>(m.factor_n));
      anchor_terms(rest_rows.data(), anchor_rest_rhs.data());
      rest_offset = std::make_unique<RestOffsetSkinning>(m, g, s);
      free_linear_part.resize(9 * m.free_count());
    }
  }

  static PredictorBasis empty_basis(int F) {
    PredictorBasis b;
    b.features = F;
    return b;
  }

  void build_channel_kernel(const TorqueChannel& c, const std::vector<Vec3>& rest, const std::vector<int32_t>& rhs_row) {
    const TorqueModel& m = model;
    ChannelKernel ck;
    ck.triangles.formulation = m.formulation;
    for (uint32_t t : c.triangles) {
      ck.triangles.active_triangles.push_back(static_cast<uint32_t>(ck.triangles.triangles.size()));
      ck.triangles.triangles.push_back(m.triangles[m.active_triangles[t]]);
      ck.triangles.area.push_back(m.area[t]);
      ck.triangles.rest_frame_inverse.insert(ck.triangles.rest_frame_inverse.end(), m.rest_frame_inverse.begin() + 9 * t,
                                             m.rest_frame_inverse.begin() + 9 * (t + 1));
    }
    const int F = m.feature_count();
    ck.none = empty_basis(F);
    ck.basis = derive_predictor_basis(c.predictor_delta, c.triangles.size(), F);
    ck.kernel = std::make_unique<TriangleKernel>(ck.triangles, ck.none, ck.basis, rest, rhs_row);
    ck.z.resize(ck.basis.rank);
    channel_kernels.push_back(std::move(ck));
  }

  // The anchors' terms of the right-hand side, Σ a y_o per factor row, from the packed rows `at`.
  void anchor_terms(const float* at, float* rows) const {
    for (uint32_t i = 0; i < factor.n; ++i) {
      PackedRow acc = {0.f, 0.f, 0.f, 0.f};
      for (uint32_t e = anchor_offset[i]; e < anchor_offset[i + 1]; ++e)
        acc += anchor_weight[e] * load_row(at + 4 * static_cast<size_t>(anchor_vertex[e]));
      store_row(rows + 4 * static_cast<size_t>(i), acc);
    }
  }

  // The welded → glTF copies, the normals step, and the two skinning streams.
  void build_vertex_maps() {
    const TorqueModel& m = model;
    const size_t nw = m.welded_count();
    rest_normal = rest_normals(m, rig);
    group_by_key(m.weld_map, nw, copy_offset, copy_vertex);
    for (uint32_t i = 0; i < m.factor_n; ++i) {
      const uint32_t w = m.free_vertices[m.factor_perm[i]];
      row_vertex.push_back(w);
      row_copy.push_back(copy_vertex[copy_offset[w]]);
      for (uint32_t e = copy_offset[w] + 1; e < copy_offset[w + 1]; ++e) {
        extra_copy_row.push_back(i);
        extra_copy.push_back(copy_vertex[e]);
      }
    }

    normal_correction = std::make_unique<NormalCorrection>(m, copy_offset, copy_vertex, kernel->lbs_face_rows());
    // The skinning streams: welded vertices (their representatives' influences) with their seam
    // copies, and plain LBS of every glTF vertex onto itself. The welded stream skins the vertices
    // away from the free region first (unit normals: their final ones), then the near anchors and
    // then the free vertices, whose normals the normals step turns and renormalises (so they need no
    // normalising here); the free vertices' positions come from the solve.
    std::vector<uint8_t> group(nw, 0);  // 0 far, 1 near anchor, 2 free
    for (uint32_t w : normal_correction->near_vertices()) group[w] = 1;
    for (uint32_t w : m.free_vertices) group[w] = 2;
    std::vector<uint32_t> order, sources, offset(1, 0), copies;
    for (int pass = 0; pass < 3; ++pass)
      for (uint32_t w = 0; w < nw; ++w)
        if (group[w] == pass) order.push_back(w);
    for (uint32_t w : order) {
      sources.push_back(m.representative[w]);
      copies.insert(copies.end(), copy_vertex.begin() + copy_offset[w], copy_vertex.begin() + copy_offset[w + 1]);
      offset.push_back(static_cast<uint32_t>(copies.size()));
    }
    welded_stream = make_skin_stream(rig, sources, offset, copies, rest_normal, order, nw - normal_correction->near_vertices().size(),
                                     nw - m.free_vertices.size());
    std::vector<uint32_t> identity(m.gltf_vertex_count + 1);
    std::iota(identity.begin(), identity.end(), 0u);
    const std::vector<uint32_t> vertices(identity.begin(), identity.end() - 1);
    lbs_stream = make_skin_stream(rig, vertices, identity, vertices, rest_normal);
    // The welded LBS baseline: every welded vertex in index order, all with unit normals and positions.
    lbs_welded_stream = make_skin_stream(rig, m.representative, copy_offset, copy_vertex, rest_normal);
  }

  // LBS of every welded vertex (the anchors keep it, the free region's gradients are relative to it),
  // written to all its glTF vertices with their LBS normals.
  void skin(float* positions, float* normals) {
    skin_stream(welded_stream, joint, positions, normals, y.data(), rest_offset ? free_linear_part.data() : nullptr);
    if (model.formulation != Formulation::LbsRelative)  // the normals step's LBS faces (else the kernel's)
      for (uint32_t w : normal_correction->near_vertices()) store_row(&y_lbs[4 * w], load_row(&y[4 * w]));
  }

  void build_rhs_gather() {
    const TorqueModel& m = model;
    std::vector<int32_t> free_index(m.welded_count(), -1);
    for (size_t f = 0; f < m.free_vertices.size(); ++f) free_index[m.free_vertices[f]] = static_cast<int32_t>(f);
    anchor_offset.assign(1, 0);
    std::vector<std::pair<uint32_t, double>> anchors;
    std::vector<double> merged;  // summed in double, stored as float
    for (uint32_t i = 0; i < m.factor_n; ++i) {
      const uint32_t f = m.factor_perm[i];
      anchors.clear();
      for (uint32_t e = m.incidence_offset[f]; e < m.incidence_offset[f + 1]; ++e) {
        const uint32_t k = m.incidence_triangle[e], c = m.incidence_corner[e];
        const Triangle& t = m.triangles[m.active_triangles[k]];
        for (uint32_t o : {t[(c + 1) % 3], t[(c + 2) % 3]})
          if (free_index[o] < 0) anchors.emplace_back(o, m.area[k]);
      }
      std::sort(anchors.begin(), anchors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (size_t a = 0; a < anchors.size(); ++a) {
        if (a && anchors[a].first == anchors[a - 1].first) {
          merged.back() += anchors[a].second;
          continue;
        }
        anchor_vertex.push_back(anchors[a].first);
        merged.push_back(anchors[a].second);
      }
      anchor_offset.push_back(static_cast<uint32_t>(anchor_vertex.size()));
    }
    anchor_weight.assign(merged.begin(), merged.end());
  }

  void run_frame(const Mat4* local, const double* torques, float* positions, float* normals);

  void pose_skeleton(const Mat4* local) {
    compute_world(skeleton, local, world.data());
    for (size_t j = 0; j < rig.joints.size(); ++j) joint[j] = world[rig.joints[j]] * rig.inverse_bind[j];
  }
};

Evaluator::Evaluator(const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton)
    : impl_(std::make_unique<Impl>(model, rig, skeleton)) {}
Evaluator::~Evaluator() = default;

const std::vector<Vec3>& Evaluator::welded_positions() const {
  Impl& s = *impl_;
  if (s.y_out_stale) {
    s.y_out.resize(s.y.size() / 4);
    for (size_t v = 0; v < s.y_out.size(); ++v) s.y_out[v] = Vec3(s.y[4 * v], s.y[4 * v + 1], s.y[4 * v + 2]);
    s.y_out_stale = false;
  }
  return s.y_out;
}

void Evaluator::set_stage_timing(bool on) { impl_->timing = on; }
const EvaluatorStageTimes& Evaluator::stage_times() const { return impl_->times; }

void Evaluator::Impl::run_frame(const Mat4* local, const double* torques, float* positions, float* normals) {
  Impl& s = *this;
  const TorqueModel& m = s.model;
  s.y_out_stale = true;
  std::chrono::steady_clock::time_point t0;
  auto stage = [&s, &t0](double& slot) {  // the time since the last mark into slot
    if (!s.timing) return;
    const auto t = std::chrono::steady_clock::now();
    slot = std::chrono::duration<double>(t - t0).count();
    t0 = t;
  };
  if (s.timing) {
    s.times = EvaluatorStageTimes{};
    t0 = std::chrono::steady_clock::now();
  }
  s.pose_skeleton(local);
  stage(s.times.skeleton);
  s.skin(positions, normals);
  stage(s.times.skinning);
  pose_features(m.feature_nodes, m.feature_rest_rotation, local, s.x.data());
  // One channel: its blend. Several: the base kernel at f = 0 (A x), each channel's kernel at its own.
  double fr = 0.0, fs = 0.0;
  if (!m.several_channels()) {
    const double tau_hat = normalized_torque(torques[0], m.torque_min, m.torque_max);
    fr = evaluate_blend_polynomial(m.rotation_blend, tau_hat);
    fs = evaluate_blend_polynomial(m.scale_blend, tau_hat);
  }
  for (size_t i = 0; i < m.frame_nodes.size(); ++i) {
    const int n = m.frame_nodes[i];
    s.frame[i] = n < 0 ? Mat3::Identity() : frame_rotation(s.world[n], s.rest_world_rotation[n]);
  }
  s.basis_min.project(s.x.data(), s.zmin.data());  // the features in each predictor set's basis
  s.basis_max.project(s.x.data(), s.zmax.data());
  for (ChannelKernel& ck : s.channel_kernels) ck.basis.project(s.x.data(), ck.z.data());
  stage(s.times.features);
  if (m.free_count()) {
    // Right-hand side in factor order: the anchors' terms here (at LBS, or at rest: fixed), then the
    // kernel adds the gradients'.
    if (s.rest_offset)
      std::memcpy(s.packed.data(), s.anchor_rest_rhs.data(), s.anchor_rest_rhs.size() * sizeof(float));
    else
      s.anchor_terms(s.y.data(), s.packed.data());
    stage(s.times.right_hand_side);
    s.kernel->run(s.zmin.data(), s.zmax.data(), fr, fs, s.y.data(), s.frame.data(), s.packed.data(), s.normal_correction->lbs_face_slots(),
                  NormalCorrection::kFaceStride);
    for (size_t k = 0; k < s.channel_kernels.size(); ++k) {
      const TorqueChannel& c = m.channels[k];
      const double tau_hat = normalized_torque(torques[k], c.min, c.max);
      s.channel_kernels[k].kernel->run(nullptr, s.channel_kernels[k].z.data(), evaluate_blend_polynomial(c.rotation_blend, tau_hat),
                                       evaluate_blend_polynomial(c.scale_blend, tau_hat), s.y.data(), s.frame.data(), s.packed.data(),
                                       nullptr, 0);
    }
    stage(s.times.triangles);
    s.solver->solve(s.packed.data());
    stage(s.times.solve);
    if (s.rest_offset) s.rest_offset->apply(s.free_linear_part.data(), s.y.data(), s.packed.data());  // rest space → posed
    // The solution to its welded rows and glTF copies (the first copy here, the seams' others after).
    for (uint32_t i = 0; i < s.factor.n; ++i) {
      const float* r = &s.packed[4 * static_cast<size_t>(i)];
      store_row(&s.y[4 * static_cast<size_t>(s.row_vertex[i])], load_row(r));
      std::memcpy(positions + 3 * static_cast<size_t>(s.row_copy[i]), r, 3 * sizeof(float));
    }
    for (size_t e = 0; e < s.extra_copy.size(); ++e)
      std::memcpy(positions + 3 * static_cast<size_t>(s.extra_copy[e]), &s.packed[4 * static_cast<size_t>(s.extra_copy_row[e])],
                  3 * sizeof(float));
    stage(s.times.scatter);
  }
  if (normals) s.normal_correction->run(s.y.data(), s.y_lbs.data(), m.formulation == Formulation::LbsRelative, normals);
  stage(s.times.normals);
}

void Evaluator::evaluate(const Mat4* local, double torque, float* positions, float* normals) {
  if (impl_->model.several_channels())
    throw Error("the model has " + std::to_string(impl_->model.channels.size()) +
                " torque channels; evaluate it with one torque per channel");
  impl_->run_frame(local, &torque, positions, normals);
}

void Evaluator::evaluate(const Mat4* local, const double* torques, size_t count, float* positions, float* normals) {
  if (count != impl_->model.channel_count())
    throw Error("the model has " + std::to_string(impl_->model.channel_count()) + " torque channel(s), " + std::to_string(count) +
                " torques were given");
  impl_->run_frame(local, torques, positions, normals);
}

void Evaluator::evaluate_lbs(const Mat4* local, float* positions, float* normals) {
  Impl& s = *impl_;
  s.pose_skeleton(local);
  skin_stream(s.lbs_stream, s.joint, positions, normals, nullptr);
}

void Evaluator::evaluate_lbs_welded(const Mat4* local, float* positions, float* normals) {
  Impl& s = *impl_;
  s.pose_skeleton(local);
  skin_stream(s.lbs_welded_stream, s.joint, positions, normals, nullptr);
}

}  // namespace tsk
