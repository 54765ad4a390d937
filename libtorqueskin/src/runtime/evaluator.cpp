#include <torqueskin/evaluate.h>

#include <cmath>

#include "fit/blend_polynomial.h"
#include "fit/deformation_gradient.h"
#include "fit/poisson.h"
#include "fit/polar.h"
#include "fit/pose_features.h"
#include "mesh/normals.h"
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>

namespace tsk {

struct Evaluator::Impl {
  const TorqueModel& model;
  const MeshGeometry& rig;
  const Skeleton& skeleton;
  PoissonSystem system;  // incidence + active triangles (the double factor stays empty)
  CholeskyFactor<float> factor;
  std::vector<Vec3> rest, bind;
  std::vector<Mat3> vinv;
  // Both predictors of every active triangle as doubles, feature-major: [tri][feature][18], rows 0–8
  // the minimum-torque predictor, 9–17 the maximum's. The inner loop over 18 contiguous rows
  // vectorises, and summing over features in order keeps results identical to apply_predictor.
  std::vector<double> predictors;
  std::vector<Mat3> rest_world_rotation;  // paper formulation frames
  // Scratch, sized once.
  std::vector<Mat4> world, joint;
  std::vector<Vec3> y, welded_normals;
  std::vector<double> x, rhs, solve_scratch;
  std::vector<Mat3> D, frame;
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
    system.vertex_count = static_cast<uint32_t>(nw);
    system.free_vertices = m.free_vertices;
    system.free_index.assign(nw, -1);
    for (size_t f = 0; f < m.free_vertices.size(); ++f) system.free_index[m.free_vertices[f]] = static_cast<int32_t>(f);
    system.active_triangles = m.active_triangles;
    system.area.assign(m.area.begin(), m.area.end());
    system.incidence_offset = m.incidence_offset;
    system.incidence_triangle = m.incidence_triangle;
    system.incidence_corner = m.incidence_corner;
    factor.n = m.factor_n;
    factor.perm = m.factor_perm;
    factor.col_ptr = m.factor_col_ptr;
    factor.row_index = m.factor_row_index;
    factor.values = m.factor_values;
    const size_t na = m.active_triangles.size();
    const int F = m.feature_count();
    predictors.resize(na * F * 18);
    for (size_t k = 0; k < na; ++k)
      for (int f = 0; f < F; ++f)
        for (int r = 0; r < 9; ++r) {
          predictors[(k * F + f) * 18 + r] = m.predictor_min[(9 * k + r) * F + f];
          predictors[(k * F + f) * 18 + 9 + r] = m.predictor_max[(9 * k + r) * F + f];
        }
    vinv.resize(na);
    for (size_t k = 0; k < na; ++k)
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) vinv[k](r, c) = m.rest_frame_inverse[9 * k + 3 * c + r];
    std::vector<Mat4> rest_world;
    compute_world(s, s.rest_local, rest_world);
    rest_world_rotation.resize(rest_world.size());
    for (size_t n = 0; n < rest_world.size(); ++n) rest_world_rotation[n] = rotation_part(rest_world[n]);
    world.resize(s.size());
    joint.resize(g.joints.size());
    y.resize(nw);
    welded_normals.resize(nw);
    x.resize(m.feature_count());
    rhs.resize(3 * m.free_count());
    solve_scratch.resize(3 * m.free_count());
    D.resize(na);
    frame.resize(m.frame_nodes.size());
    if (g.normals.empty()) {
      lbs_rest_normals.resize(g.vertex_count());
      vertex_normals(g.positions.data(), g.vertex_count(), g.triangles, lbs_rest_normals.data());
    }
  }

  void pose_skeleton(const Mat4* local) {
    for (int v : skeleton.order) world[v] = skeleton.parent[v] < 0 ? local[v] : Mat4(world[skeleton.parent[v]] * local[v]);
    for (size_t j = 0; j < rig.joints.size(); ++j) joint[j] = world[rig.joints[j]] * rig.inverse_bind[j];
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
  const int F = m.feature_count();
  for (size_t k = 0; k < m.active_triangles.size(); ++k) {
    double y[18] = {};
    const double* P = &s.predictors[k * F * 18];
    for (int f = 0; f < F; ++f) {
      const double xf = s.x[f];
      for (int r = 0; r < 18; ++r) y[r] += P[18 * f + r] * xf;
    }
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> ymin(y), ymax(y + 9);
    const Quat q = slerp_shortest(quat_exp(ymin.head<3>()), quat_exp(ymax.head<3>()), fr);
    const Mat3 S = unpack_symmetric((1.0 - fs) * ymin.tail<6>() + fs * ymax.tail<6>());
    Mat3 base;
    if (m.formulation == Formulation::LbsRelative) {
      const Triangle& t = m.triangles[m.active_triangles[k]];
      base = deformation_gradient(s.vinv[k], s.y[t[0]], s.y[t[1]], s.y[t[2]]);
    } else {
      base = s.frame[m.triangle_frame[k]];
    }
    s.D[k] = base * q.toRotationMatrix() * S;
  }
  if (m.free_count()) {
    assemble_poisson_rhs(s.system, m.triangles, s.rest, s.D.data(), s.y.data(), s.rhs.data());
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
