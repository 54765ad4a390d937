#include "synth/makehuman_gltf.h"

#include <torqueskin/types.h>

#include <cstdint>

#include "synth/rigid_transform.h"

namespace tsk::synth::makehuman {

namespace {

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

ojson base_document(const Rig& rig, bool skinned, const std::vector<Quat>& local_rotations, const ojson& extras,
                    const std::string& generator) {
  ojson doc;
  doc["asset"] = {{"generator", generator},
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
    const Quat& r = local_rotations[i];
    n["rotation"] = ojson::array({r.x() + 0.0, r.y() + 0.0, r.z() + 0.0, r.w() + 0.0});
    nodes.push_back(n);
  }
  doc["nodes"] = nodes;
  doc["meshes"] = ojson::array();
  if (skinned) doc["skins"] = ojson::array();
  return doc;
}

void write_rig_glb(const std::filesystem::path& file, const Rig& rig, const BodyMesh& body, const SkinWeights& sw,
                   const std::vector<Mat4>& rest_world, const std::string& generator) {
  const size_t nv = body.nv;
  const int nb = int(rig.bones.size());
  ojson doc = base_document(rig, true, rig.rest_rotations(), ojson(), generator);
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
  write_glb_atomic(file.string(), doc, bin);
}

void write_example_glb(const std::filesystem::path& file, const Rig& rig, const BodyMesh& body, const std::vector<Quat>& local_rotations,
                       const std::vector<Vec3>& positions, const ojson& extras, const std::string& generator) {
  ojson doc = base_document(rig, false, local_rotations, extras, generator);
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin);
  const int pos = b.add_floats(flatten(positions), "VEC3", 34962, true);
  const int idx = add_indices(b, body.indices, body.nv);
  b.finish();
  doc["meshes"].push_back(
      {{"name", kMeshName}, {"primitives", ojson::array({ojson{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 4}}})}});
  write_glb_atomic(file.string(), doc, bin);
}

}  // namespace tsk::synth::makehuman
