// Segment masses by the divergence theorem on the skinned surface (docs/dynamics.md, "Mass
// properties"). For each segment, in a frame whose z axis is the segment's long axis, every volume
// moment ∫ u^a v^b s^c dV is the flux of a polynomial field with no axial component (e.g. (u/2, v/2, 0)
// for the volume): such a field has no flux through a cut perpendicular to the axis, so the open
// boundary where one segment's skin hands over to the next needs no cap. Each triangle's flux is
// weighted by the segment's (linearly interpolated) skin weight and integrated exactly (the integrand
// is a polynomial of degree ≤ 4 on the triangle).
#include <torqueskin/dynamics.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "dynamics/number_text.h"
#include "dynamics/surface_caps.h"

namespace tsk {

namespace {

// Dunavant's 6-point rule, exact for polynomials of degree 4 on a triangle: barycentrics and weights.
struct QuadraturePoint {
  std::array<double, 3> b;
  double w;
};
constexpr double kA = 0.445948490915965, kB = 0.091576213509771, kWa = 0.223381589678011, kWb = 0.109951743655322;
const std::array<QuadraturePoint, 6> kRule = {{{{1 - 2 * kA, kA, kA}, kWa},
                                               {{kA, 1 - 2 * kA, kA}, kWa},
                                               {{kA, kA, 1 - 2 * kA}, kWa},
                                               {{1 - 2 * kB, kB, kB}, kWb},
                                               {{kB, 1 - 2 * kB, kB}, kWb},
                                               {{kB, kB, 1 - 2 * kB}, kWb}}};

// Volume moments of one segment in its axis frame: V, ∫(u, v, s), ∫ of the six products.
struct Moments {
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

struct AxisFrame {
  Vec3 origin = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();  // columns: u, v, s (the long axis) in world
  bool empty = true;
};

double weight_of(const SkinnedSurface& s, uint32_t vertex, size_t segment) {
  for (uint32_t i = s.influence_offset[vertex]; i < s.influence_offset[vertex + 1]; ++i)
    if (s.influence_segment[i] == segment) return s.influence_weight[i];
  return 0.0;
}

std::string segment_label(const SkinnedSurface& s, size_t k) {
  return k < s.segment_names.size() && !s.segment_names[k].empty() ? "segment " + s.segment_names[k] : "segment " + std::to_string(k);
}

// The segment's frame: origin at the weighted centroid of its vertices, s along their principal direction.
std::vector<AxisFrame> axis_frames(const SkinnedSurface& s) {
  std::vector<double> total(s.segment_count, 0.0);
  std::vector<Vec3> sum(s.segment_count, Vec3::Zero());
  std::vector<Mat3> outer(s.segment_count, Mat3::Zero());
  for (size_t v = 0; v < s.positions.size(); ++v)
    for (uint32_t i = s.influence_offset[v]; i < s.influence_offset[v + 1]; ++i) {
      const double w = s.influence_weight[i];
      const size_t k = s.influence_segment[i];
      total[k] += w;
      sum[k] += w * s.positions[v];
      outer[k] += w * s.positions[v] * s.positions[v].transpose();
    }
  std::vector<AxisFrame> frames(s.segment_count);
  for (size_t k = 0; k < s.segment_count; ++k) {
    if (!(total[k] > 0.0)) continue;
    AxisFrame& f = frames[k];
    f.empty = false;
    f.origin = sum[k] / total[k];
    const Mat3 cov = outer[k] / total[k] - f.origin * f.origin.transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
    Mat3 r = eig.eigenvectors();  // ascending eigenvalues: the last column is the long axis
    if (r.determinant() < 0) r.col(0) *= -1.0;
    f.rotation = r;
  }
  return frames;
}

// Adds one triangle's weighted fluxes to segment k's moments.
void add_triangle(const SkinnedSurface& s, const Triangle& t, size_t k, const AxisFrame& f, Moments& m) {
  std::array<Vec3, 3> p;
  std::array<double, 3> w;
  for (int c = 0; c < 3; ++c) {
    p[c] = f.rotation.transpose() * (s.positions[t[c]] - f.origin);
    w[c] = weight_of(s, t[c], k);
  }
  const Vec3 area_normal = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]);  // area · unit normal, local axes
  const double nu = area_normal.x(), nv = area_normal.y();
  for (const QuadraturePoint& q : kRule) {
    const Vec3 x = q.b[0] * p[0] + q.b[1] * p[1] + q.b[2] * p[2];
    const double weight = q.w * (q.b[0] * w[0] + q.b[1] * w[1] + q.b[2] * w[2]);
    const double u = x.x(), v = x.y(), z = x.z();
    const double radial = u * nu + v * nv;  // (u, v, 0) · n
    m.volume += weight * 0.5 * radial;
    m.first += weight * Vec3(0.5 * u * u * nu, 0.5 * v * v * nv, 0.5 * z * radial);
    const double uu = u * u * u * nu / 3, vv = v * v * v * nv / 3, zz = 0.5 * z * z * radial;
    const double uv = 0.5 * u * u * v * nu, uz = 0.5 * u * u * z * nu, vz = 0.5 * v * v * z * nv;
    Mat3 second;
    second << uu, uv, uz, uv, vv, vz, uz, vz, zz;
    m.second += weight * second;
  }
}

void check_surface(const SkinnedSurface& s, double density, const std::string& what) {
  if (!std::isfinite(density) || !(density > 0.0))
    throw Error(what + ": density " + dynamics::number_text(density) + " kg/m^3 is not a positive finite number; give e.g. 1060 (muscle)");
  if (s.influence_offset.size() != s.positions.size() + 1 || s.influence_offset.back() != s.influence_segment.size() ||
      s.influence_segment.size() != s.influence_weight.size())
    throw Error(what + ": skin influences do not match the vertices (internal)");
  for (size_t v = 0; v < s.positions.size(); ++v) {
    if (!s.positions[v].allFinite()) throw Error(what + ": vertex " + std::to_string(v) + " is not finite");
    if (s.influence_offset[v] > s.influence_offset[v + 1]) throw Error(what + ": skin influences are not in order (internal)");
  }
  for (const uint16_t k : s.influence_segment)
    if (k >= s.segment_count) throw Error(what + ": a skin influence names segment " + std::to_string(k) + " beyond the skin's joints");
  for (size_t t = 0; t < s.triangles.size(); ++t)
    for (const uint32_t v : s.triangles[t])
      if (v >= s.positions.size())
        throw Error(what + ": triangle " + std::to_string(t) + " names vertex " + std::to_string(v) + " beyond the mesh's " +
                    std::to_string(s.positions.size()));
}

}  // namespace

MassProperties mass_properties(const SkinnedSurface& surface, double density, const std::string& what) {
  check_surface(surface, density, what);
  SkinnedSurface s = surface;
  MassProperties out;
  out.boundary_loops = dynamics::cap_boundary_loops(s, what);
  for (const Triangle& t : s.triangles) out.closed_volume += s.positions[t[0]].dot(s.positions[t[1]].cross(s.positions[t[2]])) / 6.0;
  if (!std::isfinite(out.closed_volume) || !(out.closed_volume > 0.0))
    throw Error(what + ": the mesh's enclosed volume is " + dynamics::number_text(out.closed_volume) +
                " m^3, not positive (its triangles face inwards, or it encloses nothing); segment masses need a surface that "
                "encloses the limb with outward-facing triangles (counter-clockwise seen from outside)");
  const std::vector<AxisFrame> frames = axis_frames(s);
  std::vector<Moments> moments(s.segment_count);
  std::vector<size_t> touched;
  for (const Triangle& t : s.triangles) {
    touched.clear();
    for (const uint32_t v : t)
      for (uint32_t i = s.influence_offset[v]; i < s.influence_offset[v + 1]; ++i) touched.push_back(s.influence_segment[i]);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (const size_t k : touched) add_triangle(s, t, k, frames[k], moments[k]);
  }
  out.segments.resize(s.segment_count);
  for (size_t k = 0; k < s.segment_count; ++k) {
    SegmentMass& seg = out.segments[k];
    const Moments& m = moments[k];
    if (frames[k].empty) continue;
    seg.axis = frames[k].rotation.col(2);
    if (!(m.volume >= 0.0) || !std::isfinite(m.volume))
      throw Error(what + ": " + segment_label(s, k) + " encloses a volume of " + dynamics::number_text(m.volume) +
                  " m^3, not positive (its skinned region faces inwards); fix the mesh's winding or its skin weights");
    seg.volume = m.volume;
    seg.mass = density * m.volume;
    if (m.volume == 0.0) continue;
    const Vec3 c = m.first / m.volume;
    const Mat3 spread = m.second - m.volume * c * c.transpose();  // ∫ (x − c)(x − c)ᵀ dV, local axes
    const Mat3& r = frames[k].rotation;
    seg.com = frames[k].origin + r * c;
    const Mat3 spread_world = r * spread * r.transpose();
    seg.inertia = density * (spread_world.trace() * Mat3::Identity() - spread_world);
  }
  return out;
}

}  // namespace tsk
