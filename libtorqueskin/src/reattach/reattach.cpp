// reattach_model: the fitted model carried over to a rewritten copy of its asset (<torqueskin/reattach.h>).
// Order: both inputs loaded and checked, nodes matched by name, vertices by position, triangles by
// corners; the model rebuilt; only then the output checked against the inputs and written.
#include <torqueskin/fit.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/reattach.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/gltf_load.h"
#include "reattach/carry_over.h"
#include "reattach/node_mapping.h"
#include "reattach/position_match.h"
#include "reattach/quantization.h"
#include "reattach/triangle_match.h"

namespace tsk {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double bounding_diagonal(const std::vector<float>& xyz) {
  if (xyz.size() < 3) return 0.0;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const Vec3 p(xyz[i], xyz[i + 1], xyz[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// The rewritten asset's skinned mesh node: the only one, else the one named like the fitted one.
int choose_mesh_node(const tinygltf::Model& gltf, const Skeleton& sk, const std::string& wanted_name, const std::string& file) {
  const std::vector<int> nodes = skinned_mesh_nodes(gltf);
  if (nodes.size() == 1) return nodes[0];
  for (int n : nodes)
    if (!wanted_name.empty() && sk.name[n] == wanted_name) return n;
  if (nodes.empty())
    throw Error(file + ": /nodes: no node has both a mesh and a skin; reattach needs the skinned mesh the model was fitted on");
  throw Error(file + ": /nodes: " + std::to_string(nodes.size()) + " skinned mesh nodes and none is named '" + wanted_name +
              "' (the fitted mesh node); keep the mesh node's name when optimizing");
}

// The feature joints' rest rotations are the zero of the pose features: the rewrite must keep them.
void check_rest_rotations(const TorqueModel& model, const Skeleton& sk, const std::string& file) {
  for (size_t i = 0; i < model.feature_nodes.size(); ++i) {
    const int n = model.feature_nodes[i];
    const Quat q(rotation_part(sk.rest_local[n]));
    const double dot = std::min(1.0, std::abs(q.normalized().coeffs().dot(model.feature_rest_rotation[i].coeffs())));
    const double angle = 2.0 * std::acos(dot);
    if (angle > 1e-4)
      throw Error(file + ": /nodes/" + std::to_string(n) + ": the rest rotation of feature joint " + sk.label(n) + " differs by " +
                  number(angle) + " rad from the one the model was fitted at; the rest pose changed: fit again on this rig");
  }
}

// Why a surface does not correspond, in counts, with the advice that fits the most likely cause.
[[noreturn]] void refuse_surface(const std::string& where, const std::string& what, bool fewer) {
  throw Error(where + ": " + what +
              (fewer ? "; the mesh was simplified (or its rest pose changed) — re-run torqueskin fit on the optimized rig"
                     : "; vertices were added or moved beyond the quantization — re-run torqueskin fit on the optimized rig"));
}

struct Matched {
  SurfaceCorrespondence surface;
  size_t moved_triangles = 0;
  double max_distance = 0.0;
};

Matched match_surface(const TorqueModel& model, const MeshGeometry& g, const std::vector<Vec3>& new_rest, double tol,
                      const std::string& where) {
  const size_t W = model.welded_count();
  std::vector<Vec3> model_rest(W);
  for (size_t w = 0; w < W; ++w)
    model_rest[w] = Vec3(model.rest_positions[3 * w], model.rest_positions[3 * w + 1], model.rest_positions[3 * w + 2]);
  const PositionMatch pm = match_positions(model_rest, new_rest, tol);
  const size_t unmatched_new = static_cast<size_t>(std::count(pm.match.begin(), pm.match.end(), PositionMatch::kNone));
  const size_t unmatched_model = static_cast<size_t>(std::count(pm.hits.begin(), pm.hits.end(), 0u));
  const std::string within = " within " + number(tol);
  if (unmatched_model > 0)
    refuse_surface(where,
                   std::to_string(unmatched_model) + " of " + std::to_string(W) + " model vertices have no match" + within +
                       (unmatched_new ? " (and " + std::to_string(unmatched_new) + " of " + std::to_string(g.vertex_count()) +
                                            " glTF vertices here match no model vertex)"
                                      : ""),
                   true);
  if (unmatched_new > 0)
    refuse_surface(
        where, std::to_string(unmatched_new) + " of " + std::to_string(g.vertex_count()) + " glTF vertices match no model vertex" + within,
        false);
  if (pm.ambiguous > 0)
    throw Error(where + ": " + std::to_string(pm.ambiguous) + " glTF vertices lie" + within +
                " of two or more model vertices: the positions are quantized too coarsely to tell them apart; optimize with finer "
                "position quantization (gltfpack -vp 16, or -noq) and reattach again");
  Matched out;
  SurfaceCorrespondence& s = out.surface;
  s.weld_map.resize(g.vertex_count());
  s.representative.assign(W, 0xFFFFFFFFu);
  for (size_t v = 0; v < g.vertex_count(); ++v) {
    const uint32_t w = static_cast<uint32_t>(pm.match[v]);
    s.weld_map[v] = w;
    if (s.representative[w] == 0xFFFFFFFFu) s.representative[w] = static_cast<uint32_t>(v);
    out.max_distance = std::max(out.max_distance, pm.distance[v]);
  }
  s.rest.resize(W);
  for (size_t w = 0; w < W; ++w) s.rest[w] = new_rest[s.representative[w]];
  s.triangles = welded_triangles(g.triangles, s.weld_map);
  const TriangleMatch tm = match_triangles(model.triangles, s.triangles);
  if (tm.unmatched_new > 0 || tm.unmatched_model > 0)
    refuse_surface(where,
                   std::to_string(tm.unmatched_model) + " of " + std::to_string(model.triangles.size()) +
                       " model triangles are missing and " + std::to_string(tm.unmatched_new) + " of " +
                       std::to_string(s.triangles.size()) + " triangles here are new (welded, by corners)",
                   tm.unmatched_new < tm.unmatched_model);
  s.model_triangle = tm.model_triangle;
  out.moved_triangles = tm.moved;
  return out;
}

// What the writer keeps of the input's encoding, for the summary.
void describe_encoding(const tinygltf::Model& gltf, int mesh, ReattachSummary& summary) {
  int draco = 0;
  for (const auto& prim : gltf.meshes[mesh].primitives) draco += prim.extensions.count("KHR_draco_mesh_compression") ? 1 : 0;
  if (draco > 0)
    summary.notes.push_back("kept KHR_draco_mesh_compression on " + std::to_string(draco) +
                            " primitive(s) as the input encoded them (the weld map follows their decoded vertex order)");
  const auto& used = gltf.extensionsUsed;
  if (std::find(used.begin(), used.end(), "KHR_mesh_quantization") != used.end())
    summary.notes.push_back("kept KHR_mesh_quantization: the quantized attributes are written as the input stores them");
  // EXT_meshopt_compression: written again by write_fitted_asset (its note is added after the write).
}

// What the writer did with the input's EXT_meshopt_compression.
void describe_meshopt(const FittedAssetWriteSummary& written, ReattachSummary& summary) {
  if (written.meshopt_views == 0) {
    summary.warnings.push_back(
        "the input uses EXT_meshopt_compression but none of its buffer views could be compressed again losslessly: the output's "
        "buffer views are uncompressed (quantized attributes stay quantized)");
    return;
  }
  std::string note = "kept EXT_meshopt_compression on " + std::to_string(written.meshopt_views) +
                     " buffer views as the input compressed them (same modes; TSK_torque_skinning's own views are plain)";
  if (written.meshopt_unfiltered_views > 0)
    note += "; " + std::to_string(written.meshopt_unfiltered_views) +
            " of them had a filter and are written with filter NONE: their decoded values, compressed losslessly";
  summary.notes.push_back(note);
}

}  // namespace

ReattachSummary reattach_model(const std::string& optimized, const std::string& fitted, const std::string& output,
                               const ReattachOptions& options) {
  ReattachSummary summary;
  const FittedAsset fa = load_fitted_asset(fitted, {options.fitted_node});
  summary.warnings = fa.warnings;
  tinygltf::Model gltf;
  load_gltf(optimized, gltf, &summary.warnings);
  Skeleton sk = read_skeleton(gltf, optimized);
  const int node = choose_mesh_node(gltf, sk, fa.skeleton.name[fa.model.mesh_node], optimized);
  const MeshGeometry g = read_mesh_geometry(gltf, node, optimized);
  sk.skin_joints = g.joints;

  TorqueModel model = fa.model;
  remap_model_nodes(model, map_nodes_by_name(fa.skeleton, sk), fa.skeleton, fa.geometry.joints, g.joints, g.skin, optimized);
  model.mesh_node = node;
  model.skin = g.skin;
  check_rest_rotations(model, sk, optimized);

  // Every new glTF vertex skinned at the new rest pose: the space the model's rest positions live in.
  std::vector<Mat4> world, joints;
  compute_world(sk, sk.rest_local, world);
  joint_matrices(g, world, joints);
  std::vector<Vec3> new_rest(g.vertex_count());
  linear_blend_skin(g, joints.data(), g.positions.data(), nullptr, g.vertex_count(), new_rest.data());

  PositionQuantization& q = summary.quantization;
  q = detect_position_quantization(gltf, g.mesh, optimized);
  q.model_diagonal = bounding_diagonal(fa.model.rest_positions);
  derive_match_tolerance(q, gltf, g, joints);
  if (options.tolerance > 0.0) q.tolerance = options.tolerance;

  const std::string where = optimized + ": /meshes/" + std::to_string(g.mesh);
  Matched m;
  try {
    m = match_surface(fa.model, g, new_rest, q.tolerance, where);
  } catch (const Error& e) {
    // A coarse grid merges distinct vertices: say so rather than only blaming a simplification.
    if (q.quantized && q.world_step > 1e-3 * q.model_diagonal)
      throw Error(
          std::string(e.what()) + " (or POSITION was quantized too coarsely: its step is " + number(q.world_step) +
          " in the skinned space, " + number(q.world_step / q.model_diagonal) +
          " of the bounding-box diagonal, and vertices closer than that merged; quantize positions more finely, e.g. gltfpack -vp 14)");
    throw;
  }
  try {
    model = carry_over_model(model, m.surface);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what() + "; re-run torqueskin fit on the optimized rig");
  }
  summary.gltf_vertices = g.vertex_count();
  summary.model_gltf_vertices = fa.model.gltf_vertex_count;
  summary.welded_vertices = model.welded_count();
  summary.triangles = model.triangles.size();
  summary.reordered_triangles = m.moved_triangles;
  summary.max_match_distance = m.max_distance;
  for (size_t w = 0; w < 3 * model.welded_count(); w += 3) {
    const Vec3 a(model.rest_positions[w], model.rest_positions[w + 1], model.rest_positions[w + 2]);
    const Vec3 b(fa.model.rest_positions[w], fa.model.rest_positions[w + 1], fa.model.rest_positions[w + 2]);
    summary.max_rest_shift = std::max(summary.max_rest_shift, (a - b).norm());
  }
  describe_encoding(gltf, g.mesh, summary);

  check_output_against_inputs(output);
  const auto& used = gltf.extensionsUsed;
  const bool meshopt = std::find(used.begin(), used.end(), "EXT_meshopt_compression") != used.end();
  FittedAssetWriteOptions write_options;
  write_options.meshopt = meshopt;
  const FittedAssetWriteSummary written = write_fitted_asset(optimized, model, output, write_options);
  if (meshopt) describe_meshopt(written, summary);
  return summary;
}

}  // namespace tsk
