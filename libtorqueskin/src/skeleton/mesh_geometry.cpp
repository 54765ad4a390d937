#include <torqueskin/mesh_geometry.h>

#include "skeleton/gltf_read.h"

#include <tiny_gltf.h>

#include <cmath>

#include "io/accessor.h"
#include "skeleton/morph_weights.h"
#include <torqueskin/skeleton.h>

namespace tsk {

namespace {

std::string ptr_prim(int mesh, size_t p) { return "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(p); }

void append_triangles(const std::vector<uint32_t>& idx, int mode, uint32_t base, uint32_t nverts, const std::string& where,
                      std::vector<Triangle>& out) {
  for (uint32_t i : idx)
    if (i >= nverts)
      throw Error(where + ": index " + std::to_string(i) + " is out of range (the primitive has " + std::to_string(nverts) + " vertices)");
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < idx.size(); i += 3) out.push_back({base + idx[i], base + idx[i + 1], base + idx[i + 2]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i) {
      if (i % 2 == 0)
        out.push_back({base + idx[i - 2], base + idx[i - 1], base + idx[i]});
      else
        out.push_back({base + idx[i - 1], base + idx[i - 2], base + idx[i]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < idx.size(); ++i) out.push_back({base + idx[0], base + idx[i - 1], base + idx[i]});
  }
}

}  // namespace

std::vector<int> skinned_mesh_nodes(const tinygltf::Model& model) {
  std::vector<int> out;
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].mesh >= 0 && model.nodes[i].skin >= 0) out.push_back(static_cast<int>(i));
  return out;
}

MeshGeometry read_mesh_geometry(const tinygltf::Model& model, int node, const std::string& file) {
  MeshGeometry g;
  g.node = node;
  if (node < 0 || node >= static_cast<int>(model.nodes.size()))
    throw Error(file + ": node " + std::to_string(node) + " does not exist (the asset has " + std::to_string(model.nodes.size()) + ")");
  const auto& n = model.nodes[node];
  g.mesh = n.mesh;
  g.skin = n.skin;
  if (g.mesh < 0 || g.mesh >= static_cast<int>(model.meshes.size()))
    throw Error(file + ": /nodes/" + std::to_string(node) + " has no mesh (or names a mesh that does not exist)");
  const auto& mesh = model.meshes[g.mesh];
  const std::vector<double>& morph = instance_morph_weights(n.weights, mesh.weights);
  const bool skinned = g.skin >= 0;
  if (skinned) {
    if (g.skin >= static_cast<int>(model.skins.size()))
      throw Error(file + ": /nodes/" + std::to_string(node) + "/skin names a skin that does not exist");
    const auto& skin = model.skins[g.skin];
    g.joints = skin.joints;
    for (size_t j = 0; j < g.joints.size(); ++j)
      if (g.joints[j] < 0 || g.joints[j] >= static_cast<int>(model.nodes.size()))
        throw Error(file + ": /skins/" + std::to_string(g.skin) + "/joints/" + std::to_string(j) + " names a node that does not exist");
    g.inverse_bind.assign(g.joints.size(), Mat4::Identity());
    if (skin.inverseBindMatrices >= 0) {
      const std::string where = file + ": /skins/" + std::to_string(g.skin) + "/inverseBindMatrices";
      const auto ibm = read_accessor_as_double(model, skin.inverseBindMatrices, where);  // checks the index first
      if (model.accessors[skin.inverseBindMatrices].type != TINYGLTF_TYPE_MAT4) throw Error(where + ": must be a MAT4 accessor");
      if (ibm.size() < 16 * g.joints.size())
        throw Error(where + ": holds " + std::to_string(ibm.size() / 16) + " matrices for " + std::to_string(g.joints.size()) + " joints");
      for (size_t j = 0; j < g.joints.size(); ++j)
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) g.inverse_bind[j](r, c) = ibm[16 * j + 4 * c + r];
    }
    g.influence_offset.push_back(0);
  }
  for (size_t p = 0; p < mesh.primitives.size(); ++p) {
    const auto& prim = mesh.primitives[p];
    const std::string where = file + ": " + ptr_prim(g.mesh, p);
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP && prim.mode != TINYGLTF_MODE_TRIANGLE_FAN &&
        prim.mode != -1)
      throw Error(where + ": mode " + std::to_string(prim.mode) +
                  " is not a triangle mode; only triangle meshes can be skinned by this tool");
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) throw Error(where + "/attributes: has no POSITION");
    const std::vector<double> pos = read_accessor_as_double(model, pos_it->second, where + "/attributes/POSITION");
    if (accessor_components(model, pos_it->second) != 3) throw Error(where + "/attributes/POSITION: must be VEC3");
    const uint32_t nv = static_cast<uint32_t>(pos.size() / 3);
    const uint32_t base = static_cast<uint32_t>(g.positions.size());
    g.primitive_offset.push_back(base);
    std::vector<Vec3> local(nv);
    for (uint32_t i = 0; i < nv; ++i) local[i] = Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    for (size_t t = 0; t < prim.targets.size() && t < morph.size(); ++t) {
      if (morph[t] == 0.0) continue;
      auto it = prim.targets[t].find("POSITION");
      if (it == prim.targets[t].end()) continue;
      const auto d = read_accessor_as_double(model, it->second, where + "/targets/" + std::to_string(t) + "/POSITION");
      if (d.size() != pos.size()) throw Error(where + "/targets/" + std::to_string(t) + "/POSITION: count differs from POSITION");
      for (uint32_t i = 0; i < nv; ++i) local[i] += morph[t] * Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    }
    for (uint32_t i = 0; i < nv; ++i)
      if (!local[i].allFinite())
        throw Error(where + "/attributes/POSITION: vertex " + std::to_string(i) + " is not finite (NaN or Inf); fix the asset");
    g.positions.insert(g.positions.end(), local.begin(), local.end());
    auto nrm_it = prim.attributes.find("NORMAL");
    if (nrm_it != prim.attributes.end() && (p == 0 || !g.normals.empty())) {
      const std::vector<double> nrm = read_accessor_as_double(model, nrm_it->second, where + "/attributes/NORMAL");
      if (nrm.size() != pos.size()) throw Error(where + "/attributes/NORMAL: count differs from POSITION");
      for (uint32_t i = 0; i < nv; ++i) g.normals.emplace_back(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
    } else {
      g.normals.clear();
    }
    if (prim.indices >= 0) {
      append_triangles(read_accessor_as_uint(model, prim.indices, where + "/indices"), prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode,
                       base, nv, where + "/indices", g.triangles);
    } else {
      std::vector<uint32_t> seq(nv);
      for (uint32_t i = 0; i < nv; ++i) seq[i] = i;
      append_triangles(seq, prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode, base, nv, where, g.triangles);
    }
    if (!skinned) continue;
    // Influences from JOINTS_n / WEIGHTS_n pairs.
    std::vector<std::vector<uint32_t>> js;
    std::vector<std::vector<double>> ws;
    for (int set = 0;; ++set) {
      auto ji = prim.attributes.find("JOINTS_" + std::to_string(set));
      auto wi = prim.attributes.find("WEIGHTS_" + std::to_string(set));
      if (ji == prim.attributes.end() && wi == prim.attributes.end()) break;
      if (ji == prim.attributes.end() || wi == prim.attributes.end())
        throw Error(where + "/attributes: JOINTS_" + std::to_string(set) + " and WEIGHTS_" + std::to_string(set) + " must come together");
      js.push_back(read_accessor_as_uint(model, ji->second, where + "/attributes/JOINTS_" + std::to_string(set)));
      ws.push_back(read_accessor_as_double(model, wi->second, where + "/attributes/WEIGHTS_" + std::to_string(set)));
      if (js.back().size() != 4ull * nv || ws.back().size() != 4ull * nv)
        throw Error(where + "/attributes/JOINTS_" + std::to_string(set) + ": must be VEC4 with one entry per vertex");
    }
    if (js.empty()) throw Error(where + "/attributes: the node is skinned but the primitive has no JOINTS_0/WEIGHTS_0");
    for (uint32_t i = 0; i < nv; ++i) {
      double sum = 0.0;
      const size_t first = g.influence_weight.size();
      for (size_t s = 0; s < js.size(); ++s)
        for (int c = 0; c < 4; ++c) {
          const double w = ws[s][4 * i + c];
          const uint32_t j = js[s][4 * i + c];
          if (!(w >= 0.0) || !std::isfinite(w))
            throw Error(where + "/attributes/WEIGHTS_" + std::to_string(s) + ": vertex " + std::to_string(i) +
                        " has a negative or non-finite weight");
          if (w == 0.0) continue;
          if (j >= g.joints.size())
            throw Error(where + "/attributes/JOINTS_" + std::to_string(s) + ": vertex " + std::to_string(i) + " names joint " +
                        std::to_string(j) + " but the skin has " + std::to_string(g.joints.size()));
          g.influence_joint.push_back(static_cast<uint16_t>(j));
          g.influence_weight.push_back(w);
          sum += w;
        }
      if (sum <= 0.0) throw Error(where + ": skinned vertex " + std::to_string(i) + " has no weight on any joint; give it a weight");
      if (std::abs(sum - 1.0) > 2e-3) ++g.renormalized_vertices;
      for (size_t k = first; k < g.influence_weight.size(); ++k) g.influence_weight[k] /= sum;
      g.influence_offset.push_back(static_cast<uint32_t>(g.influence_weight.size()));
    }
  }
  g.primitive_offset.push_back(static_cast<uint32_t>(g.positions.size()));
  if (g.normals.size() != g.positions.size()) g.normals.clear();
  return g;
}

void joint_matrices(const MeshGeometry& geometry, const std::vector<Mat4>& world, std::vector<Mat4>& out) {
  out.resize(geometry.joints.size());
  for (size_t j = 0; j < geometry.joints.size(); ++j) out[j] = world[geometry.joints[j]] * geometry.inverse_bind[j];
}

void linear_blend_skin(const MeshGeometry& g, const Mat4* jm, const Vec3* rest, const uint32_t* ids, size_t count, Vec3* out) {
  for (size_t k = 0; k < count; ++k) {
    const uint32_t v = ids ? ids[k] : static_cast<uint32_t>(k);
    Eigen::Matrix<double, 3, 4> m = Eigen::Matrix<double, 3, 4>::Zero();
    for (uint32_t i = g.influence_offset[v]; i < g.influence_offset[v + 1]; ++i)
      m += g.influence_weight[i] * jm[g.influence_joint[i]].topRows<3>();
    out[k] = m.leftCols<3>() * rest[k] + m.col(3);
  }
}

std::vector<Vec3> world_positions(const MeshGeometry& g, const Skeleton& skeleton, const std::vector<Mat4>& world) {
  std::vector<Vec3> out(g.vertex_count());
  (void)skeleton;
  if (g.skin >= 0) {
    std::vector<Mat4> jm;
    joint_matrices(g, world, jm);
    linear_blend_skin(g, jm.data(), g.positions.data(), nullptr, g.vertex_count(), out.data());
  } else {
    const Mat4& m = world[g.node];
    for (size_t i = 0; i < out.size(); ++i) out[i] = m.block<3, 3>(0, 0) * g.positions[i] + m.block<3, 1>(0, 3);
  }
  return out;
}

}  // namespace tsk
