// The byte layout shared by the GPU blob packer (libtorqueskin/src/runtime/gpu_blob.cpp), the GLSL
// passes (runtime_glsl/shaders/*.comp, which receive the offsets below as push constants) and the host
// helpers (tsk_vulkan.h, tsk_gl.h). Dependency-free: an engine copies runtime_glsl/host/ as is.
//
// Three engine-owned buffers plus the vertex output:
//   blob   (read-only, uploaded once): 32-bit words. Words [0, kHeaderWords) are the header below;
//          then sections, each starting on a 4-word (16-byte) boundary, at the word offsets stored in
//          the header (kSection + s). Section s spans [offset[s], offset[s + 1]). Floats are IEEE
//          binary32 stored as their bits (the shaders read them with uintBitsToFloat).
//   frame  (written by the host every frame, vec4 units): torque, skinning matrices, joint rotations.
//   work   (device scratch, vec4 units): pose features, blend weights, frame rotations, welded
//          positions, gradients, the solve vector. Never read by the host.
//   output (written by the last pass): float positions and normals per glTF vertex at a caller-chosen
//          offset and stride (tight arrays, or interleaved into an engine's vertex buffer).
// An include guard, not #pragma once: the header is reachable under two paths in the build tree
// (runtime_glsl/host/ and its installed name <torqueskin/runtime_glsl/tsk_layout.h>).
#ifndef TSK_RUNTIME_GLSL_TSK_LAYOUT_H
#define TSK_RUNTIME_GLSL_TSK_LAYOUT_H
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace tsk::gpu {

constexpr uint32_t kMagic = 0x47'4B'53'54u;  // "TSKG" little-endian
// 2: LBS normals turned by the torque model's change of the one-ring (kSecRestNormal, kHdrWorkLbs).
// 3: the rest formulation (kHdrFormulation 2, kSecRestSkinInverse, kPassRestOffset).
// 4: the rest-linear formulation (kHdrFormulation 3; a version-3 reader would compose it as "rest").
constexpr uint32_t kVersion = 4;
// 5: several torque channels (kHdrChannels > 0, the channel sections, one frame vec4 per channel).
// A one-channel model still packs as version 4, byte for byte: the channel words sit in header
// padding that version 4 leaves zero, so an older reader never sees a version-5 blob as its own.
constexpr uint32_t kVersionChannels = 5;
constexpr uint32_t kMaxChannels = 16;  // the manifest's limit (TorqueModel kMaxTorqueChannels)
constexpr uint32_t kHeaderWords = 96;
constexpr uint32_t kWorkgroupSize = 64;
constexpr uint32_t kMaxBlendCoefficients = 4;  // blend polynomials up to degree 3
// Solve levels with at most this many rows are chained into one single-workgroup dispatch.
constexpr uint32_t kNarrowLevel = 4 * kWorkgroupSize;

// Header word indices.
enum Header : uint32_t {
  kHdrMagic = 0,
  kHdrVersion,
  kHdrTotalWords,
  kHdrFormulation,  // 0 LBS-relative, 1 paper, 2 rest, 3 rest-linear
  kHdrGltfVertices,
  kHdrWelded,
  kHdrTriangles,
  kHdrActive,
  kHdrFree,
  kHdrFeatureNodes,
  kHdrFeatureCount,  // F = 3 · feature nodes + 1 (9 · feature nodes + 1 with quadratic features)
  kHdrFrameNodes,    // paper formulation: frame nodes (0 otherwise)
  kHdrJoints,        // skin joints
  kHdrForwardLevels,
  kHdrBackwardLevels,
  kHdrInfluences,
  kHdrFactorOffDiagonal,  // strictly-lower non-zeros of the factor
  kHdrRingEntries,
  kHdrTorqueMin,                                               // float bits
  kHdrTorqueMax,                                               // float bits
  kHdrRotationBlend,                                           // 4 float coefficients c0..c3 (unused = 0)
  kHdrScaleBlend = kHdrRotationBlend + kMaxBlendCoefficients,  // 4 float coefficients
  // The work buffer, in vec4 units.
  kHdrWorkVec4s = kHdrScaleBlend + kMaxBlendCoefficients,
  kHdrWorkFeatures,   // [0] = (f_r, f_s, 0, 0), then x packed 4 per vec4
  kHdrWorkFrames,     // paper: 3 vec4 (columns) per frame node
  kHdrWorkPositions,  // 1 vec4 per welded vertex (LBS, then the solve overwrites the free ones; rest: then their posed offsets)
  kHdrWorkGradients,  // 3 vec4 (columns of D) per active triangle
  kHdrWorkSolve,      // 1 vec4 per free vertex, in factor order: rhs → forward → backward
  kHdrWorkLbs,        // 1 vec4 per welded vertex: its LBS position (kept for the normals pass)
  // The frame buffer (per-frame input), in vec4 units.
  kHdrInVec4s,
  kHdrInTorque,    // one vec4 (torque, 0, 0, 0); several channels: one vec4 (τ_k, f_r,k, f_s,k, 0) per channel
  kHdrInJoints,    // 3 vec4 per skin joint: rows 0..2 of world(joint) · inverse_bind
  kHdrInFeatures,  // 1 vec4 (x, y, z, w) per feature node: its local rotation
  kHdrInNodes,     // 1 vec4 per frame node (paper): R_world(n) · R_rest_world(n)ᵀ as a quaternion
  kHdrSection,     // section offsets follow (kSectionCount + 1 words, the last = total words)
};

// Sections (all 32-bit words; "f" = float bits, "u" = uint).
enum Section : uint32_t {
  kSecFeatureRest = 0,    // f ×4 per feature node: rest local rotation quaternion (x, y, z, w)
  kSecBind,               // f ×4 per welded vertex: bind-space position (x, y, z, 1)
  kSecInfluenceOffset,    // u, welded + 1: CSR into kSecInfluence
  kSecInfluence,          // 2 words per influence: u joint, f weight (weights sum to 1 per vertex)
  kSecRest,               // f ×4 per welded vertex: rest shape x̂ (x, y, z, 0)
  kSecTriangle,           // u ×4 per welded triangle: v0, v1, v2, mask (bit c set = corner c is free)
  kSecActive,             // u per active triangle: its welded triangle
  kSecArea,               // f per active triangle: rest area a_k
  kSecRestFrameInverse,   // f ×9 per active triangle: V⁻¹ column-major
  kSecPredictorMin,       // f ×9F per active triangle: [tri][row][feature]
  kSecPredictorMax,       // f ×9F per active triangle
  kSecTriangleFrame,      // u per active triangle (paper): index of its frame node
  kSecSolveFree,          // u per factor position i: the free vertex f = perm[i]
  kSecSolveVertex,        // u per factor position i: the welded vertex free_vertices[perm[i]]
  kSecIncidenceOffset,    // u, free + 1: per free vertex f, CSR into kSecIncidence
  kSecIncidence,          // u per entry: active triangle << 2 | corner
  kSecForwardPtr,         // u, free + 1: per factor row, CSR into kSecForward
  kSecForward,            // 2 words per strictly-lower entry of row i: u column j (ascending), f L_ij
  kSecDiagonal,           // f per factor position: L_ii
  kSecForwardLevelPtr,    // u, forward levels + 1: CSR into kSecForwardLevelRows
  kSecForwardLevelRows,   // u per factor position, grouped by forward level
  kSecBackwardPtr,        // u, free + 1: per factor column, CSR into kSecBackward
  kSecBackward,           // 2 words per strictly-lower entry of column j: u row i (ascending), f L_ij
  kSecBackwardLevelPtr,   // u, backward levels + 1
  kSecBackwardLevelRows,  // u per factor position, grouped by backward level
  kSecRingOffset,         // u, welded + 1: per welded vertex, CSR into kSecRing
  kSecRing,               // u per entry: incident welded triangle (ascending)
  kSecWeldMap,            // u per glTF vertex: its welded vertex
  kSecRestNormal,         // f ×4 per glTF vertex: bind-space normal N_v (x, y, z, 0)
  kSecRestSkinInverse,    // rest: f ×12 per factor position: L_v(rest)⁻¹ of its vertex, 3 columns (x, y, z, 0); else empty
  kSectionCount,
};
static_assert(kHdrSection + kSectionCount + 1 <= kHeaderWords, "header too small");

// Several channels (version 5): after the section table, the channel count K and the offsets of the
// channel sections (kChannelSectionCount + 1 words, the last = the end of the last one). All zero
// in a one-channel blob.
constexpr uint32_t kHdrChannels = kHdrSection + kSectionCount + 1;
constexpr uint32_t kHdrChannelSection = kHdrChannels + 1;
enum ChannelSection : uint32_t {
  kSecChannel = 0,            // f ×12 per channel: τ_min, τ_max, rotation blend c0..c3, scale blend c0..c3, 0, 0
  kSecTriangleChannelOffset,  // u, active + 1: per active triangle, CSR into kSecTriangleChannel
  kSecTriangleChannel,        // 2 words per (triangle, channel) entry, channels ascending: u channel, u delta row
  kSecChannelDelta,           // f ×9F per delta row: B_k of one listed triangle, [row][feature]
  kChannelSectionCount,
};
constexpr uint32_t kChannelWords = 12;
static_assert(kHdrChannelSection + kChannelSectionCount + 1 <= kHeaderWords, "header too small for the channel table");

// The frame's per-channel vec4s from the blob's channel section: (τ_k, f_r,k(τ̂_k), f_s,k(τ̂_k), 0),
// τ̂ = (τ − τ_min)/(τ_max − τ_min), the blends clamped Horner polynomials (as the CPU evaluates them,
// in double). `frame_torque` points at the frame buffer's kHdrInTorque vec4; K = blob[kHdrChannels].
inline void channel_frame(const uint32_t* blob, const double* torques, float* frame_torque) {
  const uint32_t k_count = blob[kHdrChannels];
  const uint32_t* c = blob + blob[kHdrChannelSection + kSecChannel];
  auto f = [](uint32_t bits) {
    float v;
    static_assert(sizeof v == sizeof bits, "binary32");
    std::memcpy(&v, &bits, 4);
    return static_cast<double>(v);
  };
  auto blend = [&f](const uint32_t* coef, double t) {
    double v = 0.0;
    for (int d = 3; d >= 0; --d) v = v * t + f(coef[d]);
    return v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v;
  };
  for (uint32_t k = 0; k < k_count; ++k, c += kChannelWords) {
    const double t = (torques[k] - f(c[0])) / (f(c[1]) - f(c[0]));
    float* out = frame_torque + 4 * k;
    out[0] = static_cast<float>(torques[k]);
    out[1] = static_cast<float>(blend(c + 2, t));
    out[2] = static_cast<float>(blend(c + 2 + kMaxBlendCoefficients, t));
    out[3] = 0.0f;
  }
}

// The passes, in dispatch order. Forward and backward solves are one dispatch per level.
enum Pass : uint32_t {
  kPassFeatures = 0,  // pose features, blend weights f_r f_s, frame rotations
  kPassSkin,          // linear blend skinning of every welded vertex
  kPassGradient,      // min/max predictors, torque blend, deformation gradient per active triangle
  kPassRhs,           // right-hand side (gather), written permuted: z = P b
  kPassForward,       // L z = z: one wide level, or a run of narrow levels in one workgroup
  kPassBackward,      // Lᵀ w = z, likewise; scatters w into the welded positions
  kPassRestOffset,    // rest formulations: y = LBS + L(q) L(rest)⁻¹ (w − x̂) per free vertex (no dispatch otherwise)
  kPassNormals,       // per glTF vertex: LBS normal turned by the one-ring's change + scatter
  kPassCount,
};
constexpr const char* kPassNames[kPassCount] = {"features",      "skin",           "gradient",    "rhs",
                                                "solve_forward", "solve_backward", "rest_offset", "normals"};

// Push constants (Vulkan) / std140 uniform block at binding 0 (OpenGL): only 32-bit scalars, so the
// two layouts agree. One struct for every pass (each reads the fields it names); 120 bytes.
struct PassParams {
  uint32_t count;                           // invocations that do work (threads ≥ count return)
  uint32_t level;                           // solve passes: the level
  uint32_t pos_offset, nrm_offset, stride;  // normals pass: output floats at offset + stride · vertex
  uint32_t work_features, work_frames, work_positions, work_gradients, work_solve;
  uint32_t frame_torque, frame_joints, frame_features, frame_nodes;
  uint32_t sec[16];  // the pass's own parameters, named by its list below (slot i = the i-th name)
};
static_assert(sizeof(PassParams) == 120, "push constants must stay ≤ 128 bytes");

// The names of the parameters, the one source of truth for host and shaders. X(name, GLSL type), in
// PassParams order: TSK_PARAMS_COMMON the fields before sec[], then per pass the names of its sec[]
// slots. pass_params() fills the slots by name (slot::<pass>::<name>), and the build generates the
// shaders' parameter block from the same lists (runtime_glsl/gen/glsl_prelude.cpp writes
// tsk_prelude.glsl; each shader includes it after `#define TSK_PASS_<PASS>`), so a shader reads a
// slot by the name the host wrote it under. The build also fails when a shader reads a name its pass
// does not have, or leaves one of its pass's slots unread. "float": the slot holds float bits.
// The tables stay as written: clang-format does not settle on continued macro lines.
// clang-format off
#define TSK_PARAMS_COMMON(X)                                                                        \
  X(count, uint) X(level, uint) X(pos_offset, uint) X(nrm_offset, uint) X(stride, uint)             \
  X(work_features, uint) X(work_frames, uint) X(work_positions, uint) X(work_gradients, uint)       \
  X(work_solve, uint) X(frame_torque, uint) X(frame_joints, uint) X(frame_features, uint)           \
  X(frame_nodes, uint)
#define TSK_PARAMS_FEATURES(X)                                                                      \
  X(sec_feature_rest, uint) X(feature_nodes, uint) X(frame_node_count, uint) X(feature_count, uint) \
  X(torque_min, float) X(torque_max, float) X(rb0, float) X(rb1, float) X(rb2, float) X(rb3, float) \
  X(sb0, float) X(sb1, float) X(sb2, float) X(sb3, float) X(feature_stride, uint)
#define TSK_PARAMS_SKIN(X) X(sec_bind, uint) X(sec_influence_offset, uint) X(sec_influence, uint) X(work_lbs, uint)
#define TSK_PARAMS_GRADIENT(X)                                                                      \
  X(sec_active, uint) X(sec_triangle, uint) X(sec_rest_frame_inverse, uint) X(sec_predictor_min, uint) \
  X(sec_predictor_max, uint) X(sec_triangle_frame, uint) X(feature_count, uint) X(formulation, uint) \
  X(channel_count, uint) X(sec_triangle_channel_offset, uint) X(sec_triangle_channel, uint)        \
  X(sec_channel_delta, uint)
#define TSK_PARAMS_RHS(X)                                                                           \
  X(sec_solve_free, uint) X(sec_incidence_offset, uint) X(sec_incidence, uint) X(sec_active, uint)  \
  X(sec_triangle, uint) X(sec_area, uint) X(sec_rest, uint) X(formulation, uint)
// Both solves: the factor's rows (forward) or columns (backward) as (index, value) pairs.
#define TSK_PARAMS_SOLVE(X)                                                                         \
  X(sec_level_ptr, uint) X(sec_level_rows, uint) X(sec_factor_ptr, uint) X(sec_factor, uint)        \
  X(sec_diagonal, uint) X(sec_solve_vertex, uint) X(level_count, uint)
#define TSK_PARAMS_REST_OFFSET(X)                                                                   \
  X(sec_solve_vertex, uint) X(sec_rest, uint) X(sec_influence_offset, uint) X(sec_influence, uint)  \
  X(sec_rest_skin_inverse, uint) X(work_lbs, uint)
#define TSK_PARAMS_NORMALS(X)                                                                       \
  X(sec_weld_map, uint) X(sec_ring_offset, uint) X(sec_ring, uint) X(sec_triangle, uint)            \
  X(sec_rest_normal, uint) X(sec_influence_offset, uint) X(sec_influence, uint) X(work_lbs, uint)
// Every pass in Pass order: P(its kPassNames name, its slot namespace, its list).
#define TSK_PASS_PARAMS(P)                                                                          \
  P(features, features, TSK_PARAMS_FEATURES) P(skin, skin, TSK_PARAMS_SKIN)                         \
  P(gradient, gradient, TSK_PARAMS_GRADIENT) P(rhs, rhs, TSK_PARAMS_RHS)                            \
  P(solve_forward, solve, TSK_PARAMS_SOLVE) P(solve_backward, solve, TSK_PARAMS_SOLVE)              \
  P(rest_offset, rest_offset, TSK_PARAMS_REST_OFFSET) P(normals, normals, TSK_PARAMS_NORMALS)

// slot::<pass>::<name>: the index into PassParams::sec of a pass's parameter; kCount: how many.
namespace slot {
#define TSK_SLOT_INDEX(name, type) name,
namespace common { enum : uint32_t { TSK_PARAMS_COMMON(TSK_SLOT_INDEX) kCount }; }
namespace features { enum : uint32_t { TSK_PARAMS_FEATURES(TSK_SLOT_INDEX) kCount }; }
namespace skin { enum : uint32_t { TSK_PARAMS_SKIN(TSK_SLOT_INDEX) kCount }; }
namespace gradient { enum : uint32_t { TSK_PARAMS_GRADIENT(TSK_SLOT_INDEX) kCount }; }
namespace rhs { enum : uint32_t { TSK_PARAMS_RHS(TSK_SLOT_INDEX) kCount }; }
namespace solve { enum : uint32_t { TSK_PARAMS_SOLVE(TSK_SLOT_INDEX) kCount }; }
namespace rest_offset { enum : uint32_t { TSK_PARAMS_REST_OFFSET(TSK_SLOT_INDEX) kCount }; }
namespace normals { enum : uint32_t { TSK_PARAMS_NORMALS(TSK_SLOT_INDEX) kCount }; }
#undef TSK_SLOT_INDEX
}  // namespace slot
// clang-format on

// The common names are PassParams' fields, at their places; every pass's list fits in sec[].
#define TSK_CHECK_COMMON_FIELD(name, type) \
  static_assert(offsetof(PassParams, name) == 4 * slot::common::name, "TSK_PARAMS_COMMON: " #name " is not at its PassParams place");
TSK_PARAMS_COMMON(TSK_CHECK_COMMON_FIELD)
#undef TSK_CHECK_COMMON_FIELD
static_assert(offsetof(PassParams, sec) == 4 * slot::common::kCount, "TSK_PARAMS_COMMON must name every field before sec[]");
#define TSK_CHECK_PASS_SLOTS(pass, ns, list) \
  static_assert(slot::ns::kCount <= sizeof(PassParams::sec) / sizeof(uint32_t), "too many parameters for PassParams::sec: " #pass);
TSK_PASS_PARAMS(TSK_CHECK_PASS_SLOTS)
#undef TSK_CHECK_PASS_SLOTS
static_assert(slot::features::rb3 == slot::features::rb0 + 3 && slot::features::sb3 == slot::features::sb0 + 3,
              "pass_params writes the blend coefficients as runs");

// The lists as data (the prelude generator and tests read them): name and GLSL type per slot.
struct ParamName {
  const char* name;
  const char* glsl_type;
};
struct PassParamNames {
  const char* pass;        // kPassNames[p]
  const ParamName* names;  // slot i of PassParams::sec
  uint32_t count;
};
#define TSK_PARAM_NAME(name, type) ParamName{#name, #type},
inline constexpr ParamName kCommonParamNames[] = {TSK_PARAMS_COMMON(TSK_PARAM_NAME)};
#define TSK_PASS_NAME_ARRAY(pass, ns, list) inline constexpr ParamName k_##pass##_param_names[] = {list(TSK_PARAM_NAME)};
TSK_PASS_PARAMS(TSK_PASS_NAME_ARRAY)
#undef TSK_PASS_NAME_ARRAY
#undef TSK_PARAM_NAME
#define TSK_PASS_NAMES_ENTRY(pass, ns, list) PassParamNames{#pass, k_##pass##_param_names, slot::ns::kCount},
inline constexpr PassParamNames kPassParamNames[kPassCount] = {TSK_PASS_PARAMS(TSK_PASS_NAMES_ENTRY)};
#undef TSK_PASS_NAMES_ENTRY

// Output placement of positions and normals (floats). Tight arrays by default.
struct OutputLayout {
  uint32_t pos_offset = 0, nrm_offset = 0, stride = 3;  // nrm_offset 0 = right after the positions
};

inline uint32_t groups(uint32_t n) { return (n + kWorkgroupSize - 1) / kWorkgroupSize; }

// Fills the parameters of `pass` (and the levels [level, level + level_count) for the solves) from a
// host copy of the whole blob (`header` points at its first word; the solves read their level sizes
// from the blob). Returns the invocation count of a single-level dispatch (0: nothing to do).
inline uint32_t pass_params(const uint32_t* header, Pass pass, uint32_t level, const OutputLayout& out, PassParams& p,
                            uint32_t level_count = 1) {
  p = PassParams{};
  const uint32_t* s = header + kHdrSection;
  p.level = level;
  p.work_features = header[kHdrWorkFeatures];
  p.work_frames = header[kHdrWorkFrames];
  p.work_positions = header[kHdrWorkPositions];
  p.work_gradients = header[kHdrWorkGradients];
  p.work_solve = header[kHdrWorkSolve];
  p.frame_torque = header[kHdrInTorque];
  p.frame_joints = header[kHdrInJoints];
  p.frame_features = header[kHdrInFeatures];
  p.frame_nodes = header[kHdrInNodes];
  const uint32_t nv = header[kHdrGltfVertices];
  p.pos_offset = out.pos_offset;
  p.stride = out.stride;
  p.nrm_offset = out.nrm_offset ? out.nrm_offset : out.pos_offset + 3 * nv;
  switch (pass) {
    case kPassFeatures: {
      namespace n = slot::features;
      p.count = header[kHdrFeatureNodes] + header[kHdrFrameNodes] + 1;  // +1: bias and blend weights
      p.sec[n::sec_feature_rest] = s[kSecFeatureRest];
      p.sec[n::feature_nodes] = header[kHdrFeatureNodes];
      p.sec[n::frame_node_count] = header[kHdrFrameNodes];
      p.sec[n::feature_count] = header[kHdrFeatureCount];
      p.sec[n::torque_min] = header[kHdrTorqueMin];
      p.sec[n::torque_max] = header[kHdrTorqueMax];
      for (uint32_t c = 0; c < kMaxBlendCoefficients; ++c) {
        p.sec[n::rb0 + c] = header[kHdrRotationBlend + c];
        p.sec[n::sb0 + c] = header[kHdrScaleBlend + c];
      }
      // Features per node: 3 (θ̃) or 9 (θ̃ and its 6 quadratic products, when the fit uses them).
      p.sec[n::feature_stride] = header[kHdrFeatureNodes] ? (header[kHdrFeatureCount] - 1) / header[kHdrFeatureNodes] : 3;
      break;
    }
    case kPassSkin: {
      namespace n = slot::skin;
      p.count = header[kHdrWelded];
      p.sec[n::sec_bind] = s[kSecBind];
      p.sec[n::sec_influence_offset] = s[kSecInfluenceOffset];
      p.sec[n::sec_influence] = s[kSecInfluence];
      p.sec[n::work_lbs] = header[kHdrWorkLbs];
      break;
    }
    case kPassGradient: {
      namespace n = slot::gradient;
      p.count = header[kHdrFree] ? header[kHdrActive] : 0;
      p.sec[n::sec_active] = s[kSecActive];
      p.sec[n::sec_triangle] = s[kSecTriangle];
      p.sec[n::sec_rest_frame_inverse] = s[kSecRestFrameInverse];
      p.sec[n::sec_predictor_min] = s[kSecPredictorMin];
      p.sec[n::sec_predictor_max] = s[kSecPredictorMax];
      p.sec[n::sec_triangle_frame] = s[kSecTriangleFrame];
      p.sec[n::feature_count] = header[kHdrFeatureCount];
      p.sec[n::formulation] = header[kHdrFormulation];
      p.sec[n::channel_count] = header[kHdrChannels];
      p.sec[n::sec_triangle_channel_offset] = header[kHdrChannelSection + kSecTriangleChannelOffset];
      p.sec[n::sec_triangle_channel] = header[kHdrChannelSection + kSecTriangleChannel];
      p.sec[n::sec_channel_delta] = header[kHdrChannelSection + kSecChannelDelta];
      break;
    }
    case kPassRhs: {
      namespace n = slot::rhs;
      p.count = header[kHdrFree];
      p.sec[n::sec_solve_free] = s[kSecSolveFree];
      p.sec[n::sec_incidence_offset] = s[kSecIncidenceOffset];
      p.sec[n::sec_incidence] = s[kSecIncidence];
      p.sec[n::sec_active] = s[kSecActive];
      p.sec[n::sec_triangle] = s[kSecTriangle];
      p.sec[n::sec_area] = s[kSecArea];
      p.sec[n::sec_rest] = s[kSecRest];
      p.sec[n::formulation] = header[kHdrFormulation];
      break;
    }
    case kPassForward:
    case kPassBackward: {
      namespace n = slot::solve;
      const bool fwd = pass == kPassForward;
      const uint32_t lp = s[fwd ? kSecForwardLevelPtr : kSecBackwardLevelPtr];
      p.count = level < header[fwd ? kHdrForwardLevels : kHdrBackwardLevels] ? header[lp + level + 1] - header[lp + level] : 0;
      p.sec[n::sec_level_ptr] = lp;
      p.sec[n::sec_level_rows] = s[fwd ? kSecForwardLevelRows : kSecBackwardLevelRows];
      p.sec[n::sec_factor_ptr] = s[fwd ? kSecForwardPtr : kSecBackwardPtr];
      p.sec[n::sec_factor] = s[fwd ? kSecForward : kSecBackward];
      p.sec[n::sec_diagonal] = s[kSecDiagonal];
      p.sec[n::sec_solve_vertex] = s[kSecSolveVertex];
      p.sec[n::level_count] = level_count;
      if (level_count > 1) p.count = 1;
      break;
    }
    case kPassRestOffset: {
      namespace n = slot::rest_offset;
      p.count = header[kHdrFormulation] >= 2u ? header[kHdrFree] : 0;  // rest and rest-linear
      p.sec[n::sec_solve_vertex] = s[kSecSolveVertex];
      p.sec[n::sec_rest] = s[kSecRest];
      p.sec[n::sec_influence_offset] = s[kSecInfluenceOffset];
      p.sec[n::sec_influence] = s[kSecInfluence];
      p.sec[n::sec_rest_skin_inverse] = s[kSecRestSkinInverse];
      p.sec[n::work_lbs] = header[kHdrWorkLbs];
      break;
    }
    case kPassNormals: {
      namespace n = slot::normals;
      p.count = nv;
      p.sec[n::sec_weld_map] = s[kSecWeldMap];
      p.sec[n::sec_ring_offset] = s[kSecRingOffset];
      p.sec[n::sec_ring] = s[kSecRing];
      p.sec[n::sec_triangle] = s[kSecTriangle];
      p.sec[n::sec_rest_normal] = s[kSecRestNormal];
      p.sec[n::sec_influence_offset] = s[kSecInfluenceOffset];
      p.sec[n::sec_influence] = s[kSecInfluence];
      p.sec[n::work_lbs] = header[kHdrWorkLbs];
      break;
    }
    default: p.count = 0;
  }
  return p.count;
}

// One dispatch of a frame: its pass, its group count and its push constants.
struct DispatchDesc {
  Pass pass;
  uint32_t groups;
  PassParams params;
};

// Every dispatch of one frame, in the CPU reference's order; what both host helpers record. Wide solve
// levels get their own dispatch, runs of narrow ones (≤ kNarrowLevel rows) one single-group dispatch.
// narrow_level 0 gives every level its own dispatch (tests use it to cover that path).
inline void frame_dispatches(const uint32_t* blob, const OutputLayout& out, std::vector<DispatchDesc>& list,
                             uint32_t narrow_level = kNarrowLevel) {
  list.clear();
  auto add = [&](Pass pass, uint32_t level, uint32_t level_count) {
    DispatchDesc d{pass, 0, {}};
    if (!pass_params(blob, pass, level, out, d.params, level_count)) return;
    d.groups = level_count > 1 ? 1 : groups(d.params.count);
    list.push_back(d);
  };
  add(kPassFeatures, 0, 1);
  add(kPassSkin, 0, 1);
  add(kPassGradient, 0, 1);
  add(kPassRhs, 0, 1);
  for (Pass pass : {kPassForward, kPassBackward}) {
    const bool fwd = pass == kPassForward;
    const uint32_t levels = blob[fwd ? kHdrForwardLevels : kHdrBackwardLevels];
    const uint32_t* lp = blob + blob[kHdrSection + (fwd ? kSecForwardLevelPtr : kSecBackwardLevelPtr)];
    for (uint32_t l = 0; l < levels;) {
      uint32_t run = 0;
      while (l + run < levels && lp[l + run + 1] - lp[l + run] <= narrow_level) ++run;
      if (run > 1) {
        add(pass, l, run);
        l += run;
      } else {
        add(pass, l, 1);  // a wide level, or a lone narrow one (a plain dispatch is as good)
        ++l;
      }
    }
  }
  add(kPassRestOffset, 0, 1);
  add(kPassNormals, 0, 1);
}

}  // namespace tsk::gpu

#endif  // TSK_RUNTIME_GLSL_TSK_LAYOUT_H
