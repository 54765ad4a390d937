#include "lint/smoke_evaluation.h"

#include <torqueskin/evaluate.h>
#include <torqueskin/mesh_geometry.h>
#include <torqueskin/skeleton.h>
#include <tiny_gltf.h>

#include <cmath>
#include <functional>

#include "extension/tsk_extension.h"
#include "model/rotation.h"
#include "io/gltf_load.h"

namespace tsk::lint {

namespace {

// torqueskin's own loader, as every other command runs it (so the hardened entry and the folder rule
// apply); with `allow_external` false no file is opened.
void load_tinygltf(const std::string& bytes, const std::string& name, const std::string& base_dir, bool allow_external,
                   tinygltf::Model& model) {
  const std::function<std::string(const std::string&)> no_files = [](const std::string& path) -> std::string {
    throw Error(path + ": external files are not read in this mode");
  };
  load_gltf_from_memory(bytes, name, base_dir, model, nullptr, allow_external ? nullptr : &no_files);
}

double max_deviation(const std::vector<Vec3>& a, const std::vector<float>& rest, size_t& worst) {
  double out = 0;
  worst = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    const double d = (a[v] - Vec3(rest[3 * v], rest[3 * v + 1], rest[3 * v + 2])).norm();
    if (!(d <= out)) {
      out = std::isnan(d) ? INFINITY : d;
      worst = v;
    }
  }
  return out;
}

}  // namespace

SmokeResult smoke_evaluate(const std::string& bytes, const std::string& name, const std::string& base_dir, bool allow_external,
                           const ExtensionFinding& finding, Collector& report) {
  SmokeResult r;
  const std::string& ptr = finding.pointer;
  tinygltf::Model gltf;
  Skeleton skeleton;
  TorqueModel model;
  MeshGeometry geometry;
  try {
    load_tinygltf(bytes, name, base_dir, allow_external, gltf);
    skeleton = read_skeleton(gltf, name);
    model = read_tsk_extension(gltf, name, static_cast<int>(finding.node));
    geometry = read_mesh_geometry(gltf, static_cast<int>(finding.node), name);
    if (geometry.vertex_count() != model.gltf_vertex_count)
      throw Error(name + ": TSK_torque_skinning describes " + std::to_string(model.gltf_vertex_count) + " vertices but the mesh has " +
                  std::to_string(geometry.vertex_count()));
  } catch (const std::exception& e) {
    report.add("TSK_LOAD_FAILED", ptr, std::string("torqueskin's loader rejects the asset: ") + e.what());
    return r;
  }
  check_triangles_against_mesh(model, geometry, ptr, report);
  const size_t nw = model.welded_count();
  if (nw == 0 || model.rest_positions.size() != 3 * nw) return r;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (size_t v = 0; v < nw; ++v) {
    const Vec3 p(model.rest_positions[3 * v], model.rest_positions[3 * v + 1], model.rest_positions[3 * v + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  r.diagonal = (hi - lo).norm();
  const double diag = std::max(r.diagonal, 1e-30);
  try {
    // restPositions = the representatives skinned at the rest pose (what the anchors keep).
    std::vector<Mat4> world, joints;
    compute_world(skeleton, skeleton.rest_local, world);
    joint_matrices(geometry, world, joints);
    std::vector<Vec3> bind(nw), lbs(nw);
    for (size_t v = 0; v < nw; ++v) bind[v] = geometry.positions[model.representative[v]];
    linear_blend_skin(geometry, joints.data(), bind.data(), model.representative.data(), nw, lbs.data());
    size_t worst;
    r.rest_positions_deviation = max_deviation(lbs, model.rest_positions, worst) / diag;
    if (!(r.rest_positions_deviation <= kRestPositionsTolerance))
      report.add("TSK_REST_POSITIONS_MISMATCH", pointer_join(pointer_join(ptr, "surface"), "restPositions"),
                 "Welded vertex " + std::to_string(worst) + " lies " + std::to_string(r.rest_positions_deviation) +
                     " of the bounding-box diagonal from the mesh skinned at the rest pose (tolerance " +
                     std::to_string(kRestPositionsTolerance) + "); the rig or its rest pose changed after fitting.");

    Evaluator evaluator(model, geometry, skeleton);
    std::vector<float> positions(3 * geometry.vertex_count());
    const std::vector<double> lowest = torques_at(model, 0.0), highest = torques_at(model, 1.0);
    evaluator.evaluate(skeleton.rest_local.data(), lowest.data(), lowest.size(), positions.data(), nullptr);
    r.ran = true;
    r.rest_shape_deviation = max_deviation(evaluator.welded_positions(), model.rest_positions, worst) / diag;
    if (!std::isfinite(r.rest_shape_deviation)) {
      report.add(
          "TSK_EVALUATION_FAILED", ptr,
          "Evaluating at the rest pose and the minimum torque gives non-finite positions (welded vertex " + std::to_string(worst) + ").");
    } else if (r.rest_shape_deviation > kRestShapeTolerance) {
      report.add("TSK_REST_SHAPE_NOT_REPRODUCED", ptr,
                 "At the rest pose and the minimum torque welded vertex " + std::to_string(worst) + " lies " +
                     std::to_string(r.rest_shape_deviation) + " of the bounding-box diagonal from restPositions (tolerance " +
                     std::to_string(kRestShapeTolerance) + ").");
    }
    // A bent pose at the maximum torque must stay finite.
    std::vector<Mat4> local = skeleton.rest_local;
    for (int n : model.feature_nodes)
      local[n].block<3, 3>(0, 0) = rotation_exp(Vec3(0.2, 0.3, 0.9).normalized() * 0.6) * local[n].block<3, 3>(0, 0);
    evaluator.evaluate(local.data(), highest.data(), highest.size(), positions.data(), nullptr);
    for (size_t k = 0; k < positions.size(); ++k)
      if (!std::isfinite(positions[k])) {
        report.add("TSK_EVALUATION_FAILED", ptr,
                   "Evaluating a bent pose at the maximum torque gives a non-finite position (glTF vertex " + std::to_string(k / 3) + ").");
        break;
      }
  } catch (const std::exception& e) {
    report.add("TSK_EVALUATION_FAILED", ptr, std::string("The evaluator fails: ") + e.what());
  }
  return r;
}

}  // namespace tsk::lint
