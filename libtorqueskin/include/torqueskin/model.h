// The fitted torque-skinning model: the hub every part of torqueskin reads or writes (fit produces
// it; the TSK_torque_skinning extension, the CPU evaluator and the GPU packer serialise or read it).
// Every array holds exactly what the asset stores (float32 values kept as float), so a model
// evaluated in memory right after fitting and the same model read back from its file agree bit for bit.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace tsk {

using Triangle = std::array<uint32_t, 3>;

enum class Formulation {
  // Default (docs/method.md §8): each triangle's gradient is regressed relative to its linear-blend-skinning
  // gradient, D = D_lbs(q) · R_E · S_E, on the angles of every joint that moves in the examples.
  LbsRelative,
  // The paper as written: absolute gradients D = Q_parent(b)(q) · exp(ρ̃) · S, rotational regression
  // on the triangle's joint b, scale/shear on b and its parent.
  Paper,
  // Rest space (docs/method.md §9): each triangle's gradient of the un-skinned example shape
  // u_v = x̂_v + K_v(q)⁻¹ (y_v − LBS_v(q)) relative to the rest shape x̂, D = R · S; at run time the
  // solve runs in rest space with the anchors at rest and the solved offsets are skinned,
  // y_v = LBS_v(q) + K_v(q) (p_v − x̂_v), K_v(q) = L_v(q) · L_v(rest)⁻¹ (model/vertex_skinning.h).
  Rest,
  // Rest space as `Rest`, with the gradient split linearly instead of by polar decomposition
  // (docs/method.md §12): D = [r]× + S, r the axial vector of (D − Dᵀ)/2, S = sym(D); both blended
  // linearly between min and max, so no quaternion blend and no polar decomposition in the fit.
  RestLinear,
};
const char* formulation_name(Formulation f);
// True for the formulations that solve in rest space and skin the offsets (rest, rest-linear).
inline bool rest_space(Formulation f) { return f == Formulation::Rest || f == Formulation::RestLinear; }
// The formulation named `name` (as formulation_name spells it); false for any other name.
bool formulation_from_name(const std::string& name, Formulation& out);

// One torque channel of a several-channel model (layout version 2, docs/method.md §13): the joint it
// acts on, its range and blend polynomials, and its delta predictors B_k on the triangles it affects.
// A triangle's rows are y = A x + Σ_k [f_r,k(τ̂_k) on rows 0–2, f_s,k(τ̂_k) on rows 3–8] · B_k x,
// A = predictor_min (every channel at its minimum); only the rest-linear formulation, whose
// gradient is linear in the rows, takes several channels.
constexpr int kMaxTorqueChannels = 16;  // the manifest's limit

struct TorqueChannel {
  int node = -1;
  std::string unit = "N*m";
  double min = 0.0, max = 1.0;
  std::optional<double> value;  // the channel's current torque (`torques[k].value`); absent: min
  std::vector<double> rotation_blend, scale_blend;
  std::vector<uint32_t> triangles;     // positions in active_triangles, ascending: where B_k is not zero
  std::vector<float> predictor_delta;  // per listed triangle, 9 rows × F features, row-major
};

struct TorqueModel {
  static constexpr int kVersion = 1;
  static constexpr int kChannelsVersion = 2;  // the layout with `torques` (several channels)
  Formulation formulation = Formulation::LbsRelative;

  // Where the model sits in its asset.
  int mesh_node = -1;  // the skinned mesh node
  int skin = -1;       // its skin

  // Torque: the joint it acts on, its unit and the trained range (τ̂ = (τ − min)/(max − min)).
  int torque_node = -1;
  std::string torque_unit = "N*m";
  double torque_min = 0.0, torque_max = 1.0;
  // The current torque (`torque.value`, animatable: schemas/README.md "Animating the torque");
  // absent: torque_min. Read, never written by fit.
  std::optional<double> torque_value;

  // Pose features x(q) (fit/pose_features.h): per feature joint j, with θ̃_j = log(R_local,j(q) · R_rest,jᵀ)
  // (axis-angle of the joint's rotation relative to rest, in its parent's frame), the 9 terms
  // [θx, θy, θz, θx², θy², θz², θxθy, θxθz, θyθz]; then a constant 1. F = 9·#feature_nodes + 1.
  std::vector<int> feature_nodes;
  std::vector<Quat> feature_rest_rotation;  // the rest rotations the features are relative to
  static constexpr int kTermsPerJoint = 9;
  int feature_count() const { return kTermsPerJoint * static_cast<int>(feature_nodes.size()) + 1; }

  // Blend polynomials f_r(τ̂), f_s(τ̂): coefficients c_0..c_d, clamped to [0, 1] at run time.
  std::vector<double> rotation_blend, scale_blend;

  // The welded surface.
  uint32_t gltf_vertex_count = 0;
  std::vector<uint32_t> weld_map;        // per glTF vertex (primitives in order): its welded vertex
  std::vector<uint32_t> representative;  // per welded vertex: the glTF vertex whose skin weights drive it
  std::vector<float> rest_positions;     // welded × 3: the rest shape (the mesh skinned at the rest pose)
  std::vector<Triangle> triangles;       // welded triangles (for normals)

  // Poisson reconstruction (fit/poisson.h): free vertices, the triangles that touch them, incidence,
  // and the float32 Cholesky factor of the reduced Laplacian.
  std::vector<uint32_t> free_vertices;       // welded indices, ascending
  std::vector<uint32_t> active_triangles;    // indices into `triangles`, ascending
  std::vector<float> area;                   // per active triangle
  std::vector<uint32_t> incidence_offset;    // #free + 1
  std::vector<uint32_t> incidence_triangle;  // indices into active_triangles
  std::vector<uint8_t> incidence_corner;     // 0..2
  uint32_t factor_n = 0;
  std::vector<uint32_t> factor_perm, factor_col_ptr, factor_row_index;
  std::vector<float> factor_values;

  // Per active triangle.
  std::vector<float> rest_frame_inverse;  // 9 per triangle, column-major V⁻¹
  // Predictors for minimum and maximum torque: 9 rows (axis-angle rotation 0–2, scale/shear
  // xx,yy,zz,xy,xz,yz 3–8) × F features per triangle, row-major: [tri][row][feature].
  std::vector<float> predictor_min, predictor_max;
  // Several channels (empty for a one-channel model, whose channel is torque_node/torque_min/
  // torque_max/torque_unit with rotation_blend/scale_blend and predictor_min/_max). When set,
  // predictor_max is empty, torque_node/min/max/unit mirror channels[0] and the blends are unused.
  std::vector<TorqueChannel> channels;
  // Paper formulation only: per active triangle, the node whose rotation relative to rest is the
  // triangle's frame (an index into frame_nodes; frame_nodes[i] = −1 means the identity).
  std::vector<int> frame_nodes;
  std::vector<uint16_t> triangle_frame;

  size_t welded_count() const { return representative.size(); }
  bool several_channels() const { return !channels.empty(); }
  size_t channel_count() const { return channels.empty() ? 1 : channels.size(); }
  size_t free_count() const { return free_vertices.size(); }
};

// Every channel at the same normalised torque τ̂ (0: each at its minimum, 1: at its maximum, exactly),
// one torque per channel in the model's order: what Evaluator::evaluate takes.
std::vector<double> torques_at(const TorqueModel& model, double tau_hat);
void torques_at(const TorqueModel& model, double tau_hat, double* out);  // channel_count() values, no allocation

}  // namespace tsk
