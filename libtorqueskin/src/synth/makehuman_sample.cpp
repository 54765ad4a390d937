#include "synth/makehuman_sample.h"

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
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

#include "io/gltf_guard.h"
#include "mesh/normals.h"
#include "synth/angles.h"
#include "synth/dual_quaternion_skinning.h"
#include "synth/limb_samples.h"
#include "synth/muscle_model.h"
#include "synth/rigid_transform.h"
#include "synth/sample_files.h"
#include "util/gltf_builder.h"
#include "util/json_message.h"

namespace tsk::synth {

namespace fs = std::filesystem;

namespace {
constexpr double kUnit = 0.1;      // MakeHuman's decimetres → metres
constexpr int kMaxInfluences = 8;  // JOINTS_0 + JOINTS_1; the game-engine weights have at most 7
constexpr const char* kMeshName = "body";
constexpr const char* kTorqueJoint = "lowerarm_r";
constexpr const char* kParentJoint = "upperarm_r";
constexpr const char* kTarget = "targets/arms/r-upperarm-muscle-incr.target.gz";
constexpr double kFlexMaxDeg = 120.0, kTorqueMax = 40.0;  // the arm sample's ranges (samples/README.md)

using Triangle = std::array<uint32_t, 3>;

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
  char* out =
      stbi_zlib_decode_malloc_guesssize_headerflag(z.data() + off, int(z.size() - off - 8), int(std::max<size_t>(isize, 64)), &len, 0);
  if (!out) throw Error(p.string() + ": cannot inflate (corrupt gzip data)");
  std::string s(out, size_t(len));
  std::free(out);
  return s;
}

struct Obj {
  std::vector<Vec3> v;                      // all vertices, file units
  std::vector<std::vector<uint32_t>> body;  // faces of group `body`
};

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

Quat canonical(Quat q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one sign per rotation, so the bytes are canonical
  return q;
}

struct Bone {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  Vec3 head, tail;  // glTF frame, m
  double roll = 0;
  Vec3 translation;  // local rest TRS as written
  Quat rotation;
};

struct Rig {
  std::vector<Bone> bones;
  std::vector<int> order;  // parents before children
  int find(const std::string& n) const {
    for (size_t i = 0; i < bones.size(); ++i)
      if (bones[i].name == n) return int(i);
    return -1;
  }
  // World transforms from local rotations (the rest ones, or `posed` / `posed2` for up to two bones).
  std::vector<Mat4> world(int posed = -1, const Quat& q = Quat::Identity(), int posed2 = -1, const Quat& q2 = Quat::Identity()) const {
    std::vector<Mat4> w(bones.size());
    for (int i : order) {
      const Mat4 local = trs(bones[i].translation, i == posed ? q : i == posed2 ? q2 : bones[i].rotation);
      w[i] = bones[i].parent < 0 ? local : Mat4(w[bones[i].parent] * local);
    }
    return w;
  }
};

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

// The node hierarchy shared by the rig and the examples: node 0 the mesh node (a root with identity
// transform), node 1 + i bone i.
ojson base_document(const Rig& rig, bool skinned, int posed, const Quat& q, const ojson& extras, int posed2 = -1,
                    const Quat& q2 = Quat::Identity()) {
  ojson doc;
  doc["asset"] = {{"generator", "torqueskin synth makehuman"},
                  {"version", "2.0"},
                  {"copyright", "MakeHuman base mesh hm08 and MPFB2 rig/weights/targets: CC0 1.0 (see LICENSE.md, NOTICE.md)"}};
  if (!extras.is_null()) doc["asset"]["extras"] = extras;
  ojson roots = ojson::array({0});
  for (size_t i = 0; i < rig.bones.size(); ++i)
    if (rig.bones[i].parent < 0) roots.push_back(1 + i);
  doc["scene"] = 0;
  doc["scenes"] = ojson::array({ojson{{"nodes", roots}}});
  ojson mesh_node = {{"name", kMeshName}, {"mesh", 0}};
  if (skinned) mesh_node["skin"] = 0;
  ojson nodes = ojson::array({mesh_node});
  for (size_t i = 0; i < rig.bones.size(); ++i) {
    const Bone& b = rig.bones[i];
    ojson n = {{"name", b.name}};
    if (!b.children.empty()) {
      ojson ch = ojson::array();
      for (int c : b.children) ch.push_back(1 + c);
      n["children"] = ch;
    }
    n["translation"] = ojson::array({b.translation.x() + 0.0, b.translation.y() + 0.0, b.translation.z() + 0.0});
    const Quat r = int(i) == posed ? q : int(i) == posed2 ? q2 : b.rotation;
    n["rotation"] = ojson::array({r.x() + 0.0, r.y() + 0.0, r.z() + 0.0, r.w() + 0.0});
    nodes.push_back(n);
  }
  doc["nodes"] = nodes;
  doc["meshes"] = ojson::array();
  if (skinned) doc["skins"] = ojson::array();
  return doc;
}

std::vector<float> flatten(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const Vec3& p : v) out.insert(out.end(), {float(p.x()), float(p.y()), float(p.z())});
  return out;
}

int add_indices(GltfBuilder& b, const std::vector<uint32_t>& idx, size_t vertex_count) {
  if (vertex_count < 65536) return b.add_uint16(std::vector<uint16_t>(idx.begin(), idx.end()), "SCALAR", 34963);
  return b.add_uint32(idx, "SCALAR", 34963);
}

}  // namespace

namespace {

// The body group of base.obj: one glTF vertex per OBJ vertex (no UV seams, so no splitting).
struct BodyMesh {
  std::vector<uint32_t> indices;
  std::vector<Triangle> tris;
  std::vector<Vec3> rest;  // metres, float-rounded as rig.glb stores them
  std::vector<Vec3> normals;
  size_t nv = 0;
};

// The body mesh: its vertex range checked against the groups file, faces fanned into triangles.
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

// Per body vertex: up to kMaxInfluences joints and weights, largest first.
struct SkinWeights {
  std::vector<std::array<uint8_t, kMaxInfluences>> joints;
  std::vector<std::array<float, kMaxInfluences>> weights;
  int sets = 1;  // JOINTS_n/WEIGHTS_n pairs needed
};

// Weights: up to 8 per vertex, largest first, normalised in float (largest = 1 − the others).
SkinWeights read_skin_weights(const fs::path& weights_file, const Rig& rig, size_t nv, MakehumanResult& r) {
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
    r.max_influences = std::max(r.max_influences, int(l.size()));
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

// The muscle target: per-vertex offsets of the body, in metres (helper geometry beyond the body skipped).
std::vector<Vec3> read_muscle_target(const fs::path& data, size_t nv, MakehumanResult& r) {
  std::vector<Vec3> target(nv, Vec3::Zero());
  std::istringstream in(gunzip(data / kTarget));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    long vi = -1;
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%ld %lf %lf %lf", &vi, &x, &y, &z) != 4 || vi < 0)
      throw Error((data / kTarget).string() + ": bad line '" + line + "'");
    if (size_t(vi) >= nv) continue;  // helper geometry (tights, hair, ...) is not part of the body
    target[vi] = Vec3(x, y, z) * kUnit;
    ++r.target_vertices;
    r.target_max_offset = std::max(r.target_max_offset, target[vi].norm());
  }
  return target;
}

// rig.glb: the rest body with normals, skin weights, inverse bind matrices and the game-engine skin.
void write_rig_glb(const fs::path& root, const Rig& rig, const BodyMesh& body, const SkinWeights& sw, const std::vector<Mat4>& rest_world) {
  const size_t nv = body.nv;
  const int nb = int(rig.bones.size());
  ojson doc = base_document(rig, true, -1, Quat::Identity(), ojson());
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin);
  ojson attr = {{"POSITION", b.add_floats(flatten(body.rest), "VEC3", 34962, true)},
                {"NORMAL", b.add_floats(flatten(body.normals), "VEC3", 34962)}};
  for (int s = 0; s < sw.sets; ++s) {
    std::vector<uint8_t> jt;
    std::vector<float> wt;
    for (size_t i = 0; i < nv; ++i)
      for (int k = 4 * s; k < 4 * s + 4; ++k) {
        jt.push_back(sw.joints[i][k]);
        wt.push_back(sw.weights[i][k]);
      }
    attr["JOINTS_" + std::to_string(s)] = b.add_uint8(jt, "VEC4", 34962);
    attr["WEIGHTS_" + std::to_string(s)] = b.add_floats(wt, "VEC4", 34962);
  }
  const int idx = add_indices(b, body.indices, nv);
  std::vector<float> ibm;
  for (const Mat4& w : rest_world) {
    const Mat4 inv = rigid_inverse(w);
    for (int c = 0; c < 4; ++c)
      for (int rr = 0; rr < 4; ++rr) ibm.push_back(float(inv(rr, c)));  // column-major
  }
  const int ibm_acc = b.add_floats(ibm, "MAT4");
  b.finish();
  doc["meshes"].push_back(
      {{"name", kMeshName}, {"primitives", ojson::array({ojson{{"attributes", attr}, {"indices", idx}, {"mode", 4}}})}});
  ojson skin_joints = ojson::array();
  for (int i = 0; i < nb; ++i) skin_joints.push_back(1 + i);
  ojson skin = {{"name", "game_engine"}, {"inverseBindMatrices", ibm_acc}, {"joints", skin_joints}};
  if (rig.order.size() && rig.bones[rig.order[0]].parent < 0) skin["skeleton"] = 1 + rig.order[0];
  doc["skins"].push_back(skin);
  write_glb_atomic((root / "rig.glb").string(), doc, bin);
}

// Ground truth at (φ, τ): the rest body plus the bulge-scaled muscle target, dual-quaternion skinned
// with the bones at `world` (the lower arm turned, and for heldout_parent the upper arm too); bones
// not in `moves` stay at rest.
std::vector<Vec3> makehuman_ground_truth(const Rig& rig, const BodyMesh& body, const SkinWeights& sw, const std::vector<Vec3>& target,
                                         const std::vector<Mat4>& rest_world, const std::vector<bool>& moves, double a,
                                         const std::vector<Mat4>& world) {
  const size_t nv = body.nv;
  const int nb = int(rig.bones.size());
  std::vector<DualQuat> dq(nb);
  for (int b = 0; b < nb; ++b)
    if (moves[b]) dq[b] = dual_quat_from_rigid(world[b] * rigid_inverse(rest_world[b]));
  std::vector<Vec3> y(nv);
  DualQuat q8[kMaxInfluences];
  double w8[kMaxInfluences];
  for (size_t i = 0; i < nv; ++i) {
    const Vec3 x = body.rest[i] + a * target[i];
    int n = 0;
    for (int k = 0; k < kMaxInfluences; ++k)
      if (sw.weights[i][k] > 0.0f) {
        q8[n] = dq[sw.joints[i][k]];
        w8[n++] = sw.weights[i][k];
      }
    y[i] = dual_quat_blend_apply(q8, w8, n, x);
  }
  return y;
}

}  // namespace

MakehumanResult write_makehuman_sample(const std::string& dir, const MakehumanOptions& o) {
  if (dir.empty()) throw Error("synth makehuman: no output folder given");
  if (o.data.empty()) throw Error("synth makehuman: give the MakeHuman_MPFB2 data folder with --data");
  if (o.angles < 0 || o.torques < 0) throw Error("synth makehuman: sizes must not be negative");
  const fs::path data(o.data);
  MakehumanResult r;
  r.dir = dir;

  // --- Mesh: the body group, one glTF vertex per OBJ vertex (no UV seams, so no splitting).
  const fs::path obj_file = data / "3dobjs" / "base.obj", groups_file = data / "mesh_metadata" / "basemesh_vertex_groups.json";
  const Obj obj = read_obj(obj_file);
  const ojson groups = read_json(groups_file);
  const BodyMesh body = read_body_mesh(obj, groups, obj_file, groups_file);
  const size_t nv = body.nv;

  // --- Skeleton.
  const fs::path rig_file = data / "rigs" / "standard" / "rig.game_engine.json";
  const Rig rig = read_rig(rig_file, obj.v, groups, groups_file);
  const int nb = int(rig.bones.size());
  if (nb > 256) throw Error(rig_file.string() + ": more than 256 bones do not fit UNSIGNED_BYTE joints");
  const int J = rig.find(kTorqueJoint), P = rig.find(kParentJoint);
  if (J < 0 || P < 0 || rig.bones[J].parent != P)
    throw Error(rig_file.string() + ": expected bone '" + kTorqueJoint + "' with parent '" + kParentJoint + "'");
  const std::vector<Mat4> rest_world = rig.world();

  const SkinWeights sw = read_skin_weights(data / "rigs" / "standard" / "weights.game_engine.json", rig, nv, r);
  const std::vector<Vec3> target = read_muscle_target(data, nv, r);

  // --- Flexion: lowerarm_r turns about the normal of the plane of the two arm bones (within ~13° of
  // its own +X, the rig's hinge), so the flexion is exactly the angle between the bones.
  const Vec3 yu = rest_world[P].block<3, 1>(0, 1), yl = rest_world[J].block<3, 1>(0, 1);
  const Vec3 hinge = yu.cross(yl).normalized();
  r.rest_flexion_deg = std::atan2(yu.cross(yl).norm(), yu.dot(yl)) / kDeg;
  const Vec3 axis_parent = (rest_world[P].block<3, 3>(0, 0).transpose() * hinge).normalized();
  auto flexed = [&](double flexion_deg) {
    return canonical(Quat(Eigen::AngleAxisd((flexion_deg - r.rest_flexion_deg) * kDeg, axis_parent)) * rig.bones[J].rotation);
  };
  // The bones below J (and for heldout_parent below P): the ones whose skinning matrix leaves identity.
  auto below = [&](int top) {
    std::vector<bool> out(nb, false);
    for (int b = 0; b < nb; ++b)
      for (int a = b; a >= 0; a = rig.bones[a].parent)
        if (a == top) out[b] = true;
    return out;
  };
  const std::vector<bool> moves = below(J), moves_parent = below(P);
  // heldout_parent: upperarm_r turned about the same hinge as the flexion (in its own frame), the arm
  // swinging forward in the plane of its two bones.
  auto parent_turned = [&](double turn_deg) {
    return canonical(rig.bones[P].rotation * Quat(Eigen::AngleAxisd(turn_deg * kDeg, axis_parent)));
  };

  // Bulge factor: the biceps model's crest thickening ρ(φ, τ) − ρ0 (active through the activation,
  // passive through the flexion), normalised to 1 at the largest flexion and torque.
  const MuscleParams muscle = limb_def(Limb::Arm).muscle;
  LimbDef plan_def;
  plan_def.flex_min_deg = 0.0;
  plan_def.flex_max_deg = kFlexMaxDeg;
  plan_def.torque_min = 0.0;
  plan_def.torque_max = kTorqueMax;
  const SamplePlan plan = plan_samples(plan_def, o.angles ? o.angles : 6, o.torques ? o.torques : 5);
  const std::vector<ExampleSpec> parent_plan = plan_parent_heldout(plan_def);
  const double rho0 = belly_state(muscle, 0.0, 0.0).radius;
  const double full = belly_state(muscle, kFlexMaxDeg * kDeg, kTorqueMax).radius - rho0;
  auto bulge = [&](double flexion_deg, double torque) { return (belly_state(muscle, flexion_deg * kDeg, torque).radius - rho0) / full; };

  // The licence files copied beside the sample, read now so that they are inputs before any output.
  std::vector<std::pair<std::string, std::string>> notices;
  for (const char* f : {"LICENSE.md", "NOTICE.md"}) {
    std::error_code ec;
    if (fs::is_regular_file(data / f, ec)) notices.emplace_back(f, read_bytes(data / f));
  }

  // --- Files: none is written when one would replace a file read under --data.
  const fs::path root(dir);
  std::vector<std::string> outputs{"rig.glb", "manifest.json", "heldout.json", "heldout_parent.json"};
  for (double turn : kParentTurnsDeg) outputs.push_back(parent_turn_manifest_name(turn));
  for (const auto* specs : {&plan.examples, &plan.heldout, &parent_plan})
    for (const ExampleSpec& e : *specs) outputs.push_back(e.file);
  for (const auto& notice : notices) outputs.push_back(notice.first);
  check_sample_outputs(root, outputs);
  make_sample_dir(root / "examples");
  make_sample_dir(root / "heldout");
  make_sample_dir(root / "heldout_parent");
  write_rig_glb(root, rig, body, sw, rest_world);
  auto write_example = [&](const ExampleSpec& e) {
    const Quat q = flexed(e.flexion_deg);
    const bool turned = e.parent_deg != 0.0;
    const Quat qp = turned ? parent_turned(e.parent_deg) : rig.bones[P].rotation;
    const std::vector<Mat4> world = turned ? rig.world(J, q, P, qp) : rig.world(J, q);
    const std::vector<Vec3> y =
        makehuman_ground_truth(rig, body, sw, target, rest_world, turned ? moves_parent : moves, bulge(e.flexion_deg, e.torque), world);
    // The largest skin change of the training and held-out sets (the parent's turn would swamp it).
    if (!turned)
      for (size_t i = 0; i < nv; ++i) r.max_skin_change = std::max(r.max_skin_change, (y[i] - body.rest[i]).norm());
    ojson extras = {{"torque_joint", kTorqueJoint},
                    {"flexion_deg", json_number(e.flexion_deg)},
                    {"torque", json_number(e.torque)},
                    {"bulge", bulge(e.flexion_deg, e.torque)}};
    if (turned) extras["parent_joint"] = kParentJoint, extras["parent_turn_deg"] = json_number(e.parent_deg);
    ojson doc = turned ? base_document(rig, false, J, q, extras, P, qp) : base_document(rig, false, J, q, extras);
    std::vector<uint8_t> bin;
    GltfBuilder b(doc, bin);
    const int pos = b.add_floats(flatten(y), "VEC3", 34962, true);
    const int idx = add_indices(b, body.indices, nv);
    b.finish();
    doc["meshes"].push_back(
        {{"name", kMeshName}, {"primitives", ojson::array({ojson{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 4}}})}});
    write_glb_atomic((root / e.file).string(), doc, bin);
  };
  for (const auto* specs : {&plan.examples, &plan.heldout, &parent_plan})
    for (const ExampleSpec& e : *specs) write_example(e);
  for (const auto& [name, bytes] : notices) {
    write_file_atomic((root / name).string(), bytes);
    r.copied.push_back(name);
  }
  // Manifests last: a manifest on disk means its files are complete.
  write_sample_manifest((root / "manifest.json").string(), "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, plan.examples);
  write_sample_manifest((root / "heldout.json").string(), "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, plan.heldout);
  remove_stale_examples(root / "examples", plan.examples);
  write_parent_manifests(root, "rig.glb", kMeshName, kTorqueJoint, 0.0, kTorqueMax, parent_plan);
  remove_stale_examples(root / "heldout", plan.heldout);

  r.vertices = int(nv);
  r.triangles = int(body.tris.size());
  r.joints = nb;
  r.examples = int(plan.examples.size());
  r.heldout = int(plan.heldout.size());
  r.heldout_parent = int(parent_plan.size());
  return r;
}

}  // namespace tsk::synth
