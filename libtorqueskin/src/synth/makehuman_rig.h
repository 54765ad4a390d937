// The MakeHuman body as the MakeHuman samples build it (`synth makehuman`, one arm, and
// `synth makehuman --body`, the whole body): the MPFB2 data read into the body mesh, the game-engine
// rig, its skin weights and the artist muscle targets, and the dual-quaternion ground truth skin of a
// pose. samples/makehuman_arm/README.md documents the conventions (units, frames, the rig's rest
// frames, the weights' normalisation); both samples share them through this unit.
//
// Every reader takes the MakeHuman_MPFB2 folder's files through read_regular_file (regular files only,
// each remembered as an input so that no output replaces it) and throws tsk::Error naming the file.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "util/gltf_builder.h"

namespace tsk::synth::makehuman {

constexpr double kUnit = 0.1;      // MakeHuman's decimetres → metres
constexpr int kMaxInfluences = 8;  // JOINTS_0 + JOINTS_1; the game-engine weights have at most 7
constexpr const char* kMeshName = "body";

using Triangle = std::array<uint32_t, 3>;

// The bytes of a file under --data (missing: "is --data the MakeHuman_MPFB2 folder?").
std::string read_bytes(const std::filesystem::path& p);
ojson read_json(const std::filesystem::path& p);

// One sign per rotation (w ≥ 0, normalised), so that the bytes written are canonical.
Quat canonical(Quat q);

// base.obj: all vertices (file units) and the faces of group `body`.
struct Obj {
  std::vector<Vec3> v;
  std::vector<std::vector<uint32_t>> body;
};
Obj read_obj(const std::filesystem::path& p);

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
  int find(const std::string& n) const;
  // The bones' rest local rotations (what a pose starts from).
  std::vector<Quat> rest_rotations() const;
  // World transforms from local rotations, one per bone (the rest translations kept).
  std::vector<Mat4> world(const std::vector<Quat>& local_rotations) const;
  std::vector<Mat4> world() const { return world(rest_rotations()); }
  // Per bone: whether it is `top` or below it (the bones a turn of `top` moves).
  std::vector<bool> subtree(int top) const;
};

// rig.game_engine.json: bones placed on the mesh (CUBE / MEAN / VERTEX strategies), rest frames as
// Blender builds them, written as local TRS.
Rig read_rig(const std::filesystem::path& file, const std::vector<Vec3>& obj_vertices, const ojson& groups,
             const std::filesystem::path& groups_file);

// The body group of base.obj: one glTF vertex per OBJ vertex (no UV seams, so no splitting), quads
// fanned into triangles.
struct BodyMesh {
  std::vector<uint32_t> indices;
  std::vector<Triangle> tris;
  std::vector<Vec3> rest;  // metres, float-rounded as rig.glb stores them
  std::vector<Vec3> normals;
  size_t nv = 0;
};
BodyMesh read_body_mesh(const Obj& obj, const ojson& groups, const std::filesystem::path& obj_file,
                        const std::filesystem::path& groups_file);

// Per body vertex: up to kMaxInfluences joints and weights, largest first, normalised in float
// (largest = 1 − the others).
struct SkinWeights {
  std::vector<std::array<uint8_t, kMaxInfluences>> joints;
  std::vector<std::array<float, kMaxInfluences>> weights;
  int sets = 1;            // JOINTS_n/WEIGHTS_n pairs needed
  int max_influences = 0;  // per vertex, before the cap
};
SkinWeights read_skin_weights(const std::filesystem::path& weights_file, const Rig& rig, size_t nv);

// A muscle target (targets/…/*.target.gz): per body vertex offsets in metres; the lines that move
// helper geometry beyond the body are skipped.
struct MuscleTarget {
  std::vector<Vec3> offsets;  // nv entries, zero where the target does not move the vertex
  int vertices = 0;           // body vertices it names
  double max_offset = 0;      // m
};
MuscleTarget read_muscle_target(const std::filesystem::path& file, size_t nv);

// LICENSE.md and NOTICE.md of the data folder (those present), read now so that they are inputs
// before any output is written: (file name, bytes).
std::vector<std::pair<std::string, std::string>> read_notices(const std::filesystem::path& data);

// Ground truth of a pose: `shape` (the rest body plus the muscle offsets, before skinning)
// dual-quaternion skinned with the bones at `world`; bones where `moves` is false stay exactly at rest.
std::vector<Vec3> skin_dual_quaternion(const BodyMesh& body, const SkinWeights& sw, const std::vector<Vec3>& shape,
                                       const std::vector<Mat4>& rest_world, const std::vector<bool>& moves, const std::vector<Mat4>& world);

}  // namespace tsk::synth::makehuman
