#include "synth/makehuman_rig.h"

#include <torqueskin/types.h>

// stb_image's zlib decoder, compiled here with internal linkage (nothing of stb is exported by the
// library; see io/tinygltf_impl.cpp).
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "io/gltf_guard.h"
#include "mesh/normals.h"
#include "synth/dual_quaternion_skinning.h"
#include "synth/rigid_transform.h"
#include "util/json_message.h"

namespace tsk::synth::makehuman {

namespace fs = std::filesystem;

// Through the project's regular-file reader: only regular files, and each one remembered as an input,
// so that no output of the sample replaces it.
std::string read_bytes(const fs::path& p) {
  return read_regular_file(p.string(), p.string() + ": file not found (is --data the MakeHuman_MPFB2 folder?)");
}

ojson read_json(const fs::path& p) {
  try {
    return ojson::parse(read_bytes(p));
  } catch (const ojson::exception& e) {
    throw Error(p.string() + ": not valid JSON (" + without_json_tags(e.what()) + ")");
  }
}

Quat canonical(Quat q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one sign per rotation, so the bytes are canonical
  return q;
}

namespace {

// gzip (RFC 1952) around raw deflate: the header is skipped here, stb_image (compiled into the
// library for tinygltf) inflates the rest, so no zlib dependency is added.
std::string gunzip(const fs::path& p) {
  const std::string z = read_bytes(p);
  const auto* b = reinterpret_cast<const unsigned char*>(z.data());
  if (z.size() < 18 || b[0] != 0x1f || b[1] != 0x8b || b[2] != 8) throw Error(p.string() + ": not a gzip (deflate) file");
  const unsigned flags = b[3];
  size_t off = 10;
  if (flags & 4) off += 2 + (b[off] | (b[off + 1] << 8));  // FEXTRA
  for (unsigned f : {8u, 16u})                             // FNAME, FCOMMENT: zero-terminated
    if (flags & f) {
      while (off < z.size() && b[off]) ++off;
      ++off;
    }
  if (flags & 2) off += 2;  // FHCRC
  if (off + 8 > z.size()) throw Error(p.string() + ": truncated gzip header");
  const size_t isize = b[z.size() - 4] | (b[z.size() - 3] << 8) | (b[z.size() - 2] << 16) | (size_t(b[z.size() - 1]) << 24);
  int len = 0;
  // The 8-byte trailer (CRC-32, ISIZE) stays in the input as read-ahead: this stb (2.27) refuses to
  // decode a Huffman code when fewer than 16 bits remain, even when the code is shorter (l-upperarm).
  char* out = stbi_zlib_decode_malloc_guesssize_headerflag(z.data() + off, int(z.size() - off), int(std::max<size_t>(isize, 64)), &len, 0);
  if (!out) throw Error(p.string() + ": cannot inflate (corrupt gzip data)");
  if (uint32_t(len) != uint32_t(isize)) {
    std::free(out);
    throw Error(p.string() + ": inflated " + std::to_string(len) + " bytes, the gzip trailer says " + std::to_string(isize));
  }
  std::string s(out, size_t(len));
  std::free(out);
  return s;
}

std::vector<uint32_t> group_vertices(const ojson& groups, const std::string& name, const fs::path& file) {
  if (!groups.contains(name)) throw Error(file.string() + ": no vertex group '" + name + "'");
  std::vector<uint32_t> out;
  for (const auto& r : groups[name]) {
    const uint32_t a = r.at(0).get<uint32_t>(), b = r.at(1).get<uint32_t>();
    for (uint32_t i = a; i <= b; ++i) out.push_back(i);
  }
  return out;
}

// Blender (Z up) → glTF (Y up): (x, y, z) → (x, z, −y), a proper rotation.
Mat3 blender_to_gltf() {
  Mat3 c;
  c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return c;
}

// Blender's bone matrix (vec_roll_to_mat3_normalized): the shortest rotation taking +Y to the bone
// direction, then the roll about it. In Blender's frame, as the rig's roll is defined there.
Mat3 vec_roll_to_mat3(const Vec3& nor, double roll) {
  const double x = nor.x(), y = nor.y(), z = nor.z();
  double theta = 1.0 + y;
  const double theta_alt = x * x + z * z;
  Mat3 b;
  if (theta > 6.1e-3 || theta_alt > 2.5e-4 * 2.5e-4) {
    if (theta <= 6.1e-3) theta = theta_alt * 0.5 + theta_alt * theta_alt * 0.125;
    b << 1 - x * x / theta, x, -x * z / theta,  //
        -x, y, -z,                              //
        -x * z / theta, z, 1 - z * z / theta;
  } else {
    b = Mat3::Identity();
    b(0, 0) = b(1, 1) = -1.0;
  }
  return Eigen::AngleAxisd(roll, nor).toRotationMatrix() * b;
}

Vec3 joint_position(const ojson& spec, const std::vector<Vec3>& v, const ojson& groups, const fs::path& rig_file,
                    const fs::path& groups_file, const std::string& where) {
  const std::string strategy = spec.value("strategy", "");
  std::vector<uint32_t> ids;
  if (strategy == "CUBE")
    ids = group_vertices(groups, spec.at("cube_name").get<std::string>(), groups_file);
  else if (strategy == "MEAN")
    ids = spec.at("vertex_indices").get<std::vector<uint32_t>>();
  else if (strategy == "VERTEX")
    ids = {spec.at("vertex_index").get<uint32_t>()};
  if (ids.empty()) {
    // No vertices to follow: the rig's default, in Blender's frame and metres.
    if (!spec.contains("default_position")) throw Error(rig_file.string() + ": " + where + ": no strategy and no default_position");
    const auto d = spec["default_position"].get<std::vector<double>>();
    return blender_to_gltf() * Vec3(d.at(0), d.at(1), d.at(2));
  }
  Vec3 s = Vec3::Zero();
  for (uint32_t i : ids) {
    if (i >= v.size()) throw Error(rig_file.string() + ": " + where + ": vertex " + std::to_string(i) + " is not in base.obj");
    s += v[i];
  }
  return s / double(ids.size()) * kUnit;
}

}  // namespace

Obj read_obj(const fs::path& p) {
  Obj o;
  std::istringstream in(read_bytes(p));
  std::string line, group;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() < 2) continue;
    if (line[0] == 'v' && line[1] == ' ') {
      double x = 0, y = 0, z = 0;
      if (std::sscanf(line.c_str() + 2, "%lf %lf %lf", &x, &y, &z) != 3)
        throw Error(p.string() + ":" + std::to_string(line_no) + ": bad vertex");
      o.v.emplace_back(x, y, z);
    } else if (line[0] == 'g' && line[1] == ' ') {
      std::istringstream g(line.substr(2));
      g >> group;
    } else if (line[0] == 'f' && line[1] == ' ' && group == kMeshName) {
      std::istringstream f(line.substr(2));
      std::string tok;
      std::vector<uint32_t> face;
      while (f >> tok) {
        const long i = std::strtol(tok.c_str(), nullptr, 10);  // "v/vt/vn": the vertex index comes first
        const long n = long(o.v.size());
        const long k = i > 0 ? i - 1 : n + i;  // negative = relative to the end
        if (i == 0 || k < 0 || k >= n) throw Error(p.string() + ":" + std::to_string(line_no) + ": face index out of range");
        face.push_back(uint32_t(k));
      }
      if (face.size() < 3) throw Error(p.string() + ":" + std::to_string(line_no) + ": face with fewer than 3 vertices");
      o.body.push_back(std::move(face));
    }
  }
  return o;
}

int Rig::find(const std::string& n) const {
  for (size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == n) return int(i);
  return -1;
}

std::vector<Quat> Rig::rest_rotations() const {
  std::vector<Quat> q;
  q.reserve(bones.size());
  for (const Bone& b : bones) q.push_back(b.rotation);
  return q;
}

std::vector<Mat4> Rig::world(const std::vector<Quat>& local_rotations) const {
  std::vector<Mat4> w(bones.size());
  for (int i : order) {
    const Mat4 local = trs(bones[i].translation, local_rotations[i]);
    w[i] = bones[i].parent < 0 ? local : Mat4(w[bones[i].parent] * local);
  }
  return w;
}

std::vector<bool> Rig::subtree(int top) const {
  std::vector<bool> out(bones.size(), false);
  for (int b = 0; b < int(bones.size()); ++b)
    for (int a = b; a >= 0; a = bones[a].parent)
      if (a == top) out[b] = true;
  return out;
}

Rig read_rig(const fs::path& file, const std::vector<Vec3>& v, const ojson& groups, const fs::path& groups_file) {
  const ojson j = read_json(file);
  Rig rig;
  for (const auto& [name, b] : j.items()) {
    Bone bone;
    bone.name = name;
    bone.head = joint_position(b.at("head"), v, groups, file, groups_file, name + "/head");
    bone.tail = joint_position(b.at("tail"), v, groups, file, groups_file, name + "/tail");
    bone.roll = b.value("roll", 0.0);
    if (!((bone.tail - bone.head).norm() > 1e-9)) throw Error(file.string() + ": bone '" + name + "' has zero length");
    rig.bones.push_back(bone);
  }
  for (auto& bone : rig.bones) {
    const std::string p = j[bone.name].value("parent", "");
    if (p.empty()) continue;
    bone.parent = rig.find(p);
    if (bone.parent < 0) throw Error(file.string() + ": bone '" + bone.name + "' has an unknown parent '" + p + "'");
  }
  for (size_t i = 0; i < rig.bones.size(); ++i)
    if (rig.bones[i].parent >= 0) rig.bones[rig.bones[i].parent].children.push_back(int(i));
  for (size_t i = 0; i < rig.bones.size(); ++i)
    if (rig.bones[i].parent < 0) rig.order.push_back(int(i));
  for (size_t k = 0; k < rig.order.size(); ++k)
    for (int c : rig.bones[rig.order[k]].children) rig.order.push_back(c);
  if (rig.order.size() != rig.bones.size()) throw Error(file.string() + ": the bone hierarchy has a cycle");

  // Rest frames as Blender builds them (+Y head → tail, roll about it), then as local TRS.
  const Mat3 c = blender_to_gltf();
  std::vector<Mat4> world(rig.bones.size());
  for (size_t i = 0; i < rig.bones.size(); ++i) {
    const Bone& b = rig.bones[i];
    const Vec3 dir_blender = c.transpose() * (b.tail - b.head).normalized();
    world[i] = Mat4::Identity();
    world[i].block<3, 3>(0, 0) = c * vec_roll_to_mat3(dir_blender, b.roll);
    world[i].block<3, 1>(0, 3) = b.head;
  }
  for (size_t i = 0; i < rig.bones.size(); ++i) {
    Bone& b = rig.bones[i];
    const Mat4 local = b.parent < 0 ? world[i] : Mat4(rigid_inverse(world[b.parent]) * world[i]);
    b.translation = local.block<3, 1>(0, 3);
    b.rotation = canonical(Quat(Mat3(local.block<3, 3>(0, 0))));
  }
  return rig;
}

BodyMesh read_body_mesh(const Obj& obj, const ojson& groups, const fs::path& obj_file, const fs::path& groups_file) {
  BodyMesh m;
  const std::vector<uint32_t> body_ids = group_vertices(groups, kMeshName, groups_file);
  for (size_t i = 0; i < body_ids.size(); ++i)
    if (body_ids[i] != i) throw Error(groups_file.string() + ": the 'body' group is not one range starting at vertex 0");
  const size_t nv = body_ids.size();
  m.nv = nv;
  if (nv == 0 || nv > obj.v.size()) throw Error(groups_file.string() + ": the 'body' group does not fit base.obj");
  std::vector<uint32_t>& indices = m.indices;
  for (const auto& f : obj.body) {
    for (uint32_t k : f)
      if (k >= nv)
        throw Error(obj_file.string() + ": a face of group 'body' uses vertex " + std::to_string(k) + ", outside the body range");
    for (size_t k = 1; k + 1 < f.size(); ++k) indices.insert(indices.end(), {f[0], f[k], f[k + 1]});  // fan: quads split 0-2
  }
  m.tris.resize(indices.size() / 3);
  for (size_t t = 0; t < m.tris.size(); ++t) m.tris[t] = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
  m.rest.resize(nv);
  for (size_t i = 0; i < nv; ++i) m.rest[i] = (obj.v[i] * kUnit).cast<float>().cast<double>();  // as rig.glb stores them
  m.normals.resize(nv);
  vertex_normals(m.rest.data(), nv, m.tris, m.normals.data());
  return m;
}

SkinWeights read_skin_weights(const fs::path& weights_file, const Rig& rig, size_t nv) {
  SkinWeights sw;
  const ojson wj = read_json(weights_file);
  std::vector<std::vector<std::pair<int, double>>> inf(nv);
  for (const auto& [name, list] : wj.at("weights").items()) {
    const int b = rig.find(name);
    if (b < 0) throw Error(weights_file.string() + ": weights for bone '" + name + "', which the rig does not have");
    for (const auto& e : list) {
      const size_t vi = e.at(0).get<size_t>();
      const double w = e.at(1).get<double>();
      if (vi < nv && w > 0.0) inf[vi].push_back({b, w});
    }
  }
  auto& joints = sw.joints;
  auto& weights = sw.weights;
  joints.resize(nv);
  weights.resize(nv);
  int kept_max = 0;
  for (size_t i = 0; i < nv; ++i) {
    auto& l = inf[i];
    if (l.empty()) throw Error(weights_file.string() + ": body vertex " + std::to_string(i) + " has no weight");
    std::sort(l.begin(), l.end(),
              [](const auto& a, const auto& b) { return a.second != b.second ? a.second > b.second : a.first < b.first; });
    sw.max_influences = std::max(sw.max_influences, int(l.size()));
    const int n = std::min<int>(int(l.size()), kMaxInfluences);
    kept_max = std::max(kept_max, n);
    double sum = 0;
    for (int k = 0; k < n; ++k) sum += l[k].second;
    joints[i].fill(0);
    weights[i].fill(0.0f);
    float others = 0.0f;
    for (int k = n - 1; k >= 1; --k) {
      joints[i][k] = uint8_t(l[k].first);
      weights[i][k] = float(l[k].second / sum);
      others += weights[i][k];
    }
    joints[i][0] = uint8_t(l[0].first);
    weights[i][0] = 1.0f - others;
  }
  sw.sets = kept_max > 4 ? 2 : 1;
  return sw;
}

MuscleTarget read_muscle_target(const fs::path& file, size_t nv) {
  MuscleTarget t;
  std::vector<Vec3>& target = t.offsets;
  target.assign(nv, Vec3::Zero());
  std::istringstream in(gunzip(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    long vi = -1;
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%ld %lf %lf %lf", &vi, &x, &y, &z) != 4 || vi < 0)
      throw Error(file.string() + ": bad line '" + line + "'");
    if (size_t(vi) >= nv) continue;  // helper geometry (tights, hair, ...) is not part of the body
    target[vi] = Vec3(x, y, z) * kUnit;
    ++t.vertices;
    t.max_offset = std::max(t.max_offset, target[vi].norm());
  }
  return t;
}

std::vector<std::pair<std::string, std::string>> read_notices(const fs::path& data) {
  std::vector<std::pair<std::string, std::string>> notices;
  for (const char* f : {"LICENSE.md", "NOTICE.md"}) {
    std::error_code ec;
    if (fs::is_regular_file(data / f, ec)) notices.emplace_back(f, read_bytes(data / f));
  }
  return notices;
}

std::vector<Vec3> skin_dual_quaternion(const BodyMesh& body, const SkinWeights& sw, const std::vector<Vec3>& shape,
                                       const std::vector<Mat4>& rest_world, const std::vector<bool>& moves,
                                       const std::vector<Mat4>& world) {
  const size_t nv = body.nv;
  const int nb = int(rest_world.size());
  std::vector<DualQuat> dq(nb);
  for (int b = 0; b < nb; ++b)
    if (moves[b]) dq[b] = dual_quat_from_rigid(world[b] * rigid_inverse(rest_world[b]));
  std::vector<Vec3> y(nv);
  DualQuat q8[kMaxInfluences];
  double w8[kMaxInfluences];
  for (size_t i = 0; i < nv; ++i) {
    int n = 0;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (sw.weights[i][k] > 0.0f) {
        q8[n] = dq[sw.joints[i][k]];
        w8[n++] = sw.weights[i][k];
      }
    y[i] = dual_quat_blend_apply(q8, w8, n, shape[i]);
  }
  return y;
}

}  // namespace tsk::synth::makehuman
