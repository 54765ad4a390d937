// Geometry of a synthetic limb: a tapered, slightly oval tube with rounded (capsule-like) ends along a
// straight bone chain, with a UV seam and skin weights.
//
// Frame ("limb frame"): the axis is +Y from the root joint (u = 0) to the tip (u = length); the
// direction ψ around the axis is (sin ψ, 0, cos ψ), so ψ = 0 is +Z and ψ = 90° is +X.
// Vertex order: the root pole, then `rings` rings of `segments + 1` vertices each (j = 0..segments;
// vertex j = segments repeats j = 0's position with u-texcoord 1 instead of 0: the UV seam), then the
// tip pole. Triangles are counter-clockwise seen from outside; the welded surface is closed.
#pragma once
#include <torqueskin/types.h>

#include <array>
#include <cstdint>
#include <vector>

namespace tsk::synth {

struct TubeSpec {
  double length = 0;                                // m, from the root pole (u = 0) to the tip pole
  std::vector<std::array<double, 2>> radius_knots;  // (u, radius) in m, u strictly increasing over [0, length]
  double root_cap = 0, tip_cap = 0;                 // m, axial lengths of the rounded ends
  double oval = 0, lobe = 0;                        // cross-section: R(u) · (1 + oval cos 2ψ + lobe cos 3ψ)
};

// Skin weights change from joint k to joint k + 1 across [u − half_width, u + half_width] (smootherstep),
// and are rigid (one joint, weight 1) elsewhere.
struct JointBlend {
  double u = 0;
  double half_width = 0;
};

struct LimbMesh {
  int rings = 0, segments = 0;
  std::vector<Vec3> positions;                 // limb frame, m
  std::vector<std::array<float, 2>> uvs;       // TEXCOORD_0: u around (0 → 1 with the seam), v along
  std::vector<std::array<uint8_t, 4>> joints;  // JOINTS_0: skin joint indices; unused slots are 0
  std::vector<std::array<float, 4>> weights;   // WEIGHTS_0: sum to 1 in float (unused slots 0)
  std::vector<uint32_t> indices;               // triangles
  std::vector<uint32_t> weld;                  // welded id per vertex: the seam copy maps to j = 0's index
  std::vector<double> axial;                   // u of each vertex (m)
  std::vector<double> around;                  // ψ of each vertex (rad, in [0, 2π))
};

// Mean radius of the tube at axial position u (caps included: 0 at both poles).
double tube_radius(const TubeSpec& tube, double u);
// The cross-section's radial factor at direction ψ.
double section_factor(const TubeSpec& tube, double psi);

// Skin weights at axial position u for joints 0..blends.size(): at most two non-zero.
std::vector<double> joint_weights(const std::vector<JointBlend>& blends, double u);

// Builds the tube with `rings` rings (≥ 4) placed at equal arc length along its profile and
// `segments` (≥ 6) vertices around. `blends[k]` is the boundary between skin joints k and k + 1;
// blends must not overlap. Throws tsk::Error on bad sizes or specs.
LimbMesh build_limb_mesh(const TubeSpec& tube, const std::vector<JointBlend>& blends, int rings, int segments);

// Area-weighted vertex normals (sum of the triangles' cross products), accumulated on the welded
// vertices (`weld`) so both copies of a seam vertex get the same unit normal.
std::vector<Vec3> area_weighted_normals(const std::vector<Vec3>& positions, const std::vector<uint32_t>& indices,
                                        const std::vector<uint32_t>& weld);

}  // namespace tsk::synth
