#include <torqueskin/skeleton.h>

#include "skeleton/gltf_read.h"

#include <tiny_gltf.h>

#include <Eigen/SVD>

namespace tsk {

int Skeleton::find(const std::string& key, bool allow_index) const {
  for (size_t i = 0; i < name.size(); ++i)
    if (name[i] == key) return static_cast<int>(i);
  if (allow_index && !key.empty() && key.find_first_not_of("0123456789") == std::string::npos && key.size() < 10) {
    const long v = std::stol(key);
    if (v >= 0 && v < static_cast<long>(size())) return static_cast<int>(v);
  }
  return -1;
}

std::string Skeleton::label(int node) const {
  if (node < 0 || node >= static_cast<int>(size())) return "#" + std::to_string(node);
  return name[node].empty() ? "#" + std::to_string(node) : "'" + name[node] + "'";
}

Mat4 node_local_matrix(const tinygltf::Model& model, int node) {
  const auto& n = model.nodes[node];
  Mat4 m = Mat4::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];  // glTF matrices are column-major
    return m;
  }
  Vec3 t = Vec3::Zero(), s = Vec3::Ones();
  Quat q = Quat::Identity();
  if (n.translation.size() == 3) t = Vec3(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4) q = Quat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized();
  if (n.scale.size() == 3) s = Vec3(n.scale[0], n.scale[1], n.scale[2]);
  m.block<3, 3>(0, 0) = q.toRotationMatrix() * s.asDiagonal();
  m.block<3, 1>(0, 3) = t;
  return m;
}

Skeleton read_skeleton(const tinygltf::Model& model, const std::string& file) {
  Skeleton sk;
  const int n = static_cast<int>(model.nodes.size());
  sk.parent.assign(n, -1);
  sk.name.resize(n);
  sk.rest_local.resize(n);
  for (int i = 0; i < n; ++i) {
    sk.name[i] = model.nodes[i].name;
    sk.rest_local[i] = node_local_matrix(model, i);
    if (!sk.rest_local[i].allFinite())
      throw Error(file + ": /nodes/" + std::to_string(i) +
                  ": its matrix / translation / rotation / scale holds a value that is not a finite number; fix the exporter");
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= n)
        throw Error(file + ": /nodes/" + std::to_string(i) + "/children names node " + std::to_string(c) + ", which does not exist");
      if (sk.parent[c] != -1)
        throw Error(file + ": node " + std::to_string(c) + " has two parents (" + std::to_string(sk.parent[c]) + " and " +
                    std::to_string(i) + "); glTF requires a tree");
      sk.parent[c] = i;
    }
  }
  // Parents before children; a node never reached from a root is part of a cycle.
  std::vector<char> done(n, 0);
  for (int i = 0; i < n; ++i)
    if (sk.parent[i] == -1) {
      std::vector<int> stack{i};
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        if (done[v]) continue;
        done[v] = 1;
        sk.order.push_back(v);
        const auto& ch = model.nodes[v].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
      }
    }
  for (int i = 0; i < n; ++i)
    if (!done[i]) throw Error(file + ": node " + std::to_string(i) + " is part of a cycle in the node hierarchy");
  return sk;
}

void compute_world(const Skeleton& skeleton, const Mat4* local, Mat4* world) {
  for (int v : skeleton.order) world[v] = skeleton.parent[v] < 0 ? local[v] : Mat4(world[skeleton.parent[v]] * local[v]);
}

void compute_world(const Skeleton& skeleton, const std::vector<Mat4>& local, std::vector<Mat4>& world) {
  world.resize(local.size());
  compute_world(skeleton, local.data(), world.data());
}

Mat3 rotation_part(const Mat4& m) {
  const Mat3 a = m.block<3, 3>(0, 0);
  Eigen::JacobiSVD<Mat3> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3& v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) u.col(2) *= -1.0;
  return u * v.transpose();
}

}  // namespace tsk
