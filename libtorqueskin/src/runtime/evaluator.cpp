#include <torqueskin/evaluate.h>

#include <algorithm>
#include <cmath>

#include "fit/blend_polynomial.h"
#include "fit/deformation_gradient.h"
#include "fit/poisson.h"
#include "fit/polar.h"
#include "fit/pose_features.h"
#include "mesh/normals.h"
#include "runtime/predictor_basis.h"
#include "runtime/triangle_kernel.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

struct Evaluator::Impl {
  const TorqueModel& model;
  const MeshGeometry& rig;
  const Skeleton& skeleton;
  CholeskyFactor<float> factor;
  std::vector<Vec3> rest, bind;
  // Both predictor sets in their shared low-rank bases (predictor_basis.h), and the per-triangle step.
  PredictorBasis basis_min, basis_max;
  std::unique_ptr<TriangleKernel> kernel;
  std::vector<Mat3> rest_world_rotation;  // paper formulation frames
  // Right-hand side in gather form (poisson.h's b_f, regrouped): each active triangle k contributes
  // D_k·a_k(2x̂_c − x̂_o1 − x̂_o2) (the kernel's contribution[3k + c]) to the free vertex at its corner
  // c; the anchors next to a free vertex add Σ a_k y_o, merged per (free vertex, anchor) into
  // anchor_weight.
  std::vector<uint32_t> rhs_offset, rhs_slot;  // per free vertex: slots 3k + c of contribution
  std::vector<uint32_t> anchor_offset, anchor_vertex;
  std::vector<double> anchor_weight;
  // Scratch, sized once.
  std::vector<Mat4> world, joint;
  std::vector<Vec3> y, welded_normals, contribution;
  std::vector<double> x, zmin, zmax, rhs, solve_scratch;
  std::vector<Mat3> frame;
  std::vector<Vec3> lbs_rest_normals;

  Impl(const TorqueModel& m, const MeshGeometry& g, const Skeleton& s) : model(m), rig(g), skeleton(s) {
    if (g.vertex_count() != m.gltf_vertex_count)
      throw Error("the model was fitted on a mesh of " + std::to_string(m.gltf_vertex_count) + " vertices, this mesh has " + std::to_string(g.vertex_count()));
    const size_t nw = m.welded_count();
    rest.resize(nw);
    bind.resize(nw);
    for (size_t v = 0; v < nw; ++v) {
      rest[v] = Vec3(m.rest_positions[3 * v], m.rest_positions[3 * v + 1], m.rest_positions[3 * v + 2]);
      bind[v] = g.positions[m.representative[v]];
    }
    factor.n = m.factor_n;
    factor.perm = m.factor_perm;
    factor.col_ptr = m.factor_col_ptr;
    factor.row_index = m.factor_row_index;
    factor.values = m.factor_values;
    const size_t na = m.active_triangles.size();
    const int F = m.feature_count();
    basis_min = derive_predictor_basis(m.predictor_min, na, F);
    basis_max = derive_predictor_basis(m.predictor_max, na, F);
    kernel = std::make_unique<TriangleKernel>(m, basis_min, basis_max, rest);
    zmin.resize(basis_min.rank);
    zmax.resize(basis_max.rank);
    build_rhs_gather();
    std::vector<Mat4> rest_world;
    compute_world(s, s.rest_local, rest_world);
    rest_world_rotation.resize(rest_world.size());
    for (size_t n = 0; n < rest_world.size(); ++n) rest_world_rotation[n] = rotation_part(rest_world[n]);
    world.resize(s.size());
    joint.resize(g.joints.size());
    y.resize(nw);
    welded_normals.resize(nw);
    contribution.resize(3 * na);
    x.resize(m.feature_count());
    rhs.resize(3 * m.free_count());
    solve_scratch.resize(3 * m.free_count());
    frame.resize(m.frame_nodes.size());
    if (g.normals.empty()) {
      lbs_rest_normals.resize(g.vertex_count());
      vertex_normals(g.positions.data(), g.vertex_count(), g.triangles, lbs_rest_normals.data());
    }
  }

  void build_rhs_gather() {
    const TorqueModel& m = model;
    std::vector<int32_t> free_index(m.welded_count(), -1);
    for (size_t f = 0; f < m.free_vertices.size(); ++f) free_index[m.free_vertices[f]] = static_cast<int32_t>(f);
    rhs_offset.assign(1, 0);
    anchor_offset.assign(1, 0);
    std::vector<std::pair<uint32_t, double>> anchors;
    for (size_t f = 0; f < m.free_count(); ++f) {
      anchors.clear();
      for (uint32_t e = m.incidence_offset[f]; e < m.incidence_offset[f + 1]; ++e) {
        const uint32_t k = m.incidence_triangle[e], c = m.incidence_corner[e];
        rhs_slot.push_back(3 * k + c);
        const Triangle& t = m.triangles[m.active_triangles[k]];
        for (uint32_t o : {t[(c + 1) % 3], t[(c + 2) % 3]})
          if (free_index[o] < 0) anchors.emplace_back(o, m.area[k]);
      }
      std::sort(anchors.begin(), anchors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (size_t i = 0; i < anchors.size(); ++i) {
        if (i && anchors[i].first == anchors[i - 1].first) {
          anchor_weight.back() += anchors[i].second;
          continue;
        }
        anchor_vertex.push_back(anchors[i].first);
        anchor_weight.push_back(anchors[i].second);
      }
      rhs_offset.push_back(static_cast<uint32_t>(rhs_slot.size()));
      anchor_offset.push_back(static_cast<uint32_t>(anchor_vertex.size()));
    }
  }

  void pose_skeleton(const Mat4* local) {
    for (int v : skeleton.order) world[v] = skeleton.parent[v] < 0 ? local[v] : Mat4(world[skeleton.parent[v]] * local[v]);
    for (size_t j = 0; j < rig.joints.size(); ++j) joint[j] = world[rig.joints[j]] * rig.inverse_bind[j];
  }

  // The pose features' coordinates in each predictor set's basis.
  void project_features() {
    const int F = model.feature_count();
    for (int e = 0; e < basis_min.rank; ++e) {
      zmin[e] = 0.0;
      for (int f = 0; f < F; ++f) zmin[e] += basis_min.basis[static_cast<size_t>(e) * F + f] * x[f];
    }
    for (int e = 0; e < basis_max.rank; ++e) {
      zmax[e] = 0.0;
      for (int f = 0; f < F; ++f) zmax[e] += basis_max.basis[static_cast<size_t>(e) * F + f] * x[f];
    }
  }
};

Evaluator::Evaluator(const TorqueModel& model, const MeshGeometry& rig, const Skeleton& skeleton)
    : impl_(std::make_unique<Impl>(model, rig, skeleton)) {}
Evaluator::~Evaluator() = default;

const std::vector<Vec3>& Evaluator::welded_positions() const { return impl_->y; }

void Evaluator::evaluate(const Mat4* local, double torque, float* positions, float* normals) {
  Impl& s = *impl_;
  const TorqueModel& m = s.model;
  s.pose_skeleton(local);
  // LBS of every welded vertex: the anchors keep it, the free region's gradients are relative to it.
  linear_blend_skin(s.rig, s.joint.data(), s.bind.data(), m.representative.data(), m.welded_count(), s.y.data());
  pose_features(m.feature_nodes, m.feature_rest_rotation, local, s.x.data());
  const double tau_hat = (torque - m.torque_min) / (m.torque_max - m.torque_min);
  const double fr = evaluate_blend_polynomial(m.rotation_blend, tau_hat);
  const double fs = evaluate_blend_polynomial(m.scale_blend, tau_hat);
  for (size_t i = 0; i < m.frame_nodes.size(); ++i) {
    const int n = m.frame_nodes[i];
    s.frame[i] = n < 0 ? Mat3::Identity() : Mat3(rotation_part(s.world[n]) * s.rest_world_rotation[n].transpose());
  }
  s.project_features();
  s.kernel->run(s.zmin.data(), s.zmax.data(), fr, fs, s.y.data(), s.frame.data(), s.contribution.data());
  if (m.free_count()) {
    for (size_t f = 0; f < m.free_count(); ++f) {
      Vec3 acc = Vec3::Zero();
      for (uint32_t e = s.rhs_offset[f]; e < s.rhs_offset[f + 1]; ++e) acc += s.contribution[s.rhs_slot[e]];
      for (uint32_t e = s.anchor_offset[f]; e < s.anchor_offset[f + 1]; ++e) acc += s.anchor_weight[e] * s.y[s.anchor_vertex[e]];
      for (int c = 0; c < 3; ++c) s.rhs[3 * f + c] = acc[c];
    }
    solve_with_factor(s.factor, s.rhs.data(), s.solve_scratch.data());
    for (size_t f = 0; f < m.free_count(); ++f) s.y[m.free_vertices[f]] = Vec3(s.rhs[3 * f], s.rhs[3 * f + 1], s.rhs[3 * f + 2]);
  }
  if (normals) vertex_normals(s.y.data(), s.y.size(), m.triangles, s.welded_normals.data());
  for (uint32_t v = 0; v < m.gltf_vertex_count; ++v) {
    const uint32_t w = m.weld_map[v];
    for (int c = 0; c < 3; ++c) {
      positions[3 * v + c] = static_cast<float>(s.y[w][c]);
      if (normals) normals[3 * v + c] = static_cast<float>(s.welded_normals[w][c]);
    }
  }
}

void Evaluator::evaluate_lbs(const Mat4* local, float* positions, float* normals) {
  Impl& s = *impl_;
  s.pose_skeleton(local);
  const MeshGeometry& g = s.rig;
  const std::vector<Vec3>& rest_n = g.normals.empty() ? s.lbs_rest_normals : g.normals;
  for (size_t v = 0; v < g.vertex_count(); ++v) {
    Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
    for (uint32_t i = g.influence_offset[v]; i < g.influence_offset[v + 1]; ++i) M += g.influence_weight[i] * s.joint[g.influence_joint[i]].topRows<3>();
    const Vec3 p = M.leftCols<3>() * g.positions[v] + M.col(3);
    for (int c = 0; c < 3; ++c) positions[3 * v + c] = static_cast<float>(p[c]);
    if (normals) {
      const Vec3 n = (M.leftCols<3>() * rest_n[v]).normalized();
      for (int c = 0; c < 3; ++c) normals[3 * v + c] = static_cast<float>(n[c]);
    }
  }
}

}  // namespace tsk
