#include "synth/limb_mesh.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "synth/angles.h"

namespace tsk::synth {

namespace {
constexpr int64_t kMaxVertices = 8'000'000;  // the examples are written per file; keep them loadable

// Monotone cubic (Fritsch–Carlson) through the radius knots: smooth, and never overshoots a knot,
// so the tube cannot pinch or balloon between them.
double pchip(const std::vector<std::array<double, 2>>& k, double u) {
  const size_t n = k.size();
  if (u <= k.front()[0]) return k.front()[1];
  if (u >= k.back()[0]) return k.back()[1];
  size_t i = 0;
  while (i + 2 < n && u >= k[i + 1][0]) ++i;
  auto slope = [&k](size_t a) { return (k[a + 1][1] - k[a][1]) / (k[a + 1][0] - k[a][0]); };
  auto tangent = [&](size_t a) {
    if (a == 0) return slope(0);
    if (a == n - 1) return slope(n - 2);
    const double d0 = slope(a - 1), d1 = slope(a);
    if (d0 * d1 <= 0.0) return 0.0;
    const double h0 = k[a][0] - k[a - 1][0], h1 = k[a + 1][0] - k[a][0];
    const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
    return (w1 + w2) / (w1 / d0 + w2 / d1);
  };
  const double h = k[i + 1][0] - k[i][0];
  const double t = (u - k[i][0]) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * k[i][1] + (t3 - 2 * t2 + t) * h * tangent(i) + (-2 * t3 + 3 * t2) * k[i + 1][1] +
         (t3 - t2) * h * tangent(i + 1);
}

double smootherstep(double t) {
  if (t <= 0.0) return 0.0;
  if (t >= 1.0) return 1.0;
  return t * t * t * (t * (6.0 * t - 15.0) + 10.0);
}

void check_spec(const TubeSpec& tube, const std::vector<JointBlend>& blends, int rings, int segments) {
  if (rings < 4) throw Error("limb mesh: --rings must be at least 4 (got " + std::to_string(rings) + ")");
  if (segments < 6) throw Error("limb mesh: --segments must be at least 6 (got " + std::to_string(segments) + ")");
  const int64_t nv = int64_t(rings) * (segments + 1) + 2;
  if (nv > kMaxVertices)
    throw Error("limb mesh: " + std::to_string(rings) + " rings x " + std::to_string(segments) + " segments make " + std::to_string(nv) +
                " vertices, more than the " + std::to_string(kMaxVertices) + " allowed; use fewer rings or segments");
  const auto& k = tube.radius_knots;
  if (k.size() < 2 || k.front()[0] != 0.0 || k.back()[0] != tube.length)
    throw Error("internal: limb tube radius knots must span [0, length]");
  for (size_t i = 0; i < k.size(); ++i) {
    if (!(k[i][1] > 0.0)) throw Error("internal: limb tube radius knots must be positive");
    if (i && !(k[i][0] > k[i - 1][0])) throw Error("internal: limb tube radius knots must increase in u");
  }
  if (!(tube.root_cap > 0.0 && tube.tip_cap > 0.0 && tube.root_cap + tube.tip_cap < tube.length))
    throw Error("internal: limb tube caps must be positive and shorter than the limb");
  if (!(std::abs(tube.oval) + std::abs(tube.lobe) < 0.5)) throw Error("internal: limb tube cross-section too far from round");
  double prev_end = 0.0;
  for (const auto& b : blends) {
    if (!(b.half_width > 0.0 && b.u - b.half_width >= prev_end && b.u + b.half_width < tube.length))
      throw Error("internal: limb joint blends must be positive, ordered, non-overlapping and inside the limb");
    prev_end = b.u + b.half_width;
  }
}
}  // namespace

double tube_radius(const TubeSpec& tube, double u) {
  double cap = 1.0;
  // Spherical-cap profile: radius → 0 at the poles with a vertical tangent, so the ends are round.
  if (u < tube.root_cap) {
    const double x = 1.0 - std::max(u, 0.0) / tube.root_cap;
    cap = std::sqrt(std::max(0.0, 1.0 - x * x));
  } else if (u > tube.length - tube.tip_cap) {
    const double x = 1.0 - std::max(tube.length - u, 0.0) / tube.tip_cap;
    cap = std::sqrt(std::max(0.0, 1.0 - x * x));
  }
  return pchip(tube.radius_knots, u) * cap;
}

double section_factor(const TubeSpec& tube, double psi) { return 1.0 + tube.oval * std::cos(2.0 * psi) + tube.lobe * std::cos(3.0 * psi); }

std::vector<double> joint_weights(const std::vector<JointBlend>& blends, double u) {
  std::vector<double> w(blends.size() + 1, 0.0);
  // s_k: how far the vertex has crossed from joint k to joint k + 1; blends do not overlap, so a
  // vertex is inside at most one of them and at most two weights are non-zero.
  double carried = 1.0;
  for (size_t k = 0; k < blends.size(); ++k) {
    const double s = smootherstep((u - (blends[k].u - blends[k].half_width)) / (2.0 * blends[k].half_width));
    w[k] = carried * (1.0 - s);
    carried *= s;
  }
  w.back() = carried;
  return w;
}

LimbMesh build_limb_mesh(const TubeSpec& tube, const std::vector<JointBlend>& blends, int rings, int segments) {
  check_spec(tube, blends, rings, segments);
  if (blends.size() + 1 > 255) throw Error("internal: too many joints for JOINTS_0 as unsigned bytes");

  // Arc length along the profile curve (u, R(u)), densely tabulated, places the rings evenly over the
  // round ends as well as the shaft.
  constexpr int kTable = 8192;
  std::vector<double> tu(kTable + 1), ts(kTable + 1);
  for (int k = 0; k <= kTable; ++k) tu[k] = tube.length * k / kTable;
  ts[0] = 0.0;
  for (int k = 1; k <= kTable; ++k) {
    const double du = tu[k] - tu[k - 1], dr = tube_radius(tube, tu[k]) - tube_radius(tube, tu[k - 1]);
    ts[k] = ts[k - 1] + std::sqrt(du * du + dr * dr);
  }
  const double total = ts[kTable];

  LimbMesh m;
  m.rings = rings;
  m.segments = segments;
  const size_t nv = size_t(rings) * (segments + 1) + 2;
  m.positions.reserve(nv);
  m.uvs.reserve(nv);
  m.axial.reserve(nv);
  m.around.reserve(nv);
  m.weld.reserve(nv);

  auto add_vertex = [&m](const Vec3& p, float uu, float vv, double u, double psi, uint32_t weld) {
    m.positions.push_back(p);
    m.uvs.push_back({uu, vv});
    m.axial.push_back(u);
    m.around.push_back(psi);
    m.weld.push_back(weld);
  };

  add_vertex(Vec3(0.0, 0.0, 0.0), 0.5f, 0.0f, 0.0, 0.0, 0);
  for (int i = 0; i < rings; ++i) {
    const double s = total * (i + 1) / (rings + 1);
    const size_t k = std::min<size_t>(std::upper_bound(ts.begin(), ts.end(), s) - ts.begin(), kTable);
    const double f = (s - ts[k - 1]) / (ts[k] - ts[k - 1]);
    const double u = tu[k - 1] + f * (tu[k] - tu[k - 1]);
    const double r = tube_radius(tube, u);
    const uint32_t first = static_cast<uint32_t>(m.positions.size());
    for (int j = 0; j < segments; ++j) {
      const double psi = 2.0 * kPi * j / segments;
      const double rr = r * section_factor(tube, psi);
      add_vertex(Vec3(rr * std::sin(psi), u, rr * std::cos(psi)), float(j) / float(segments), float(s / total), u, psi, first + j);
    }
    // The seam: same position as j = 0, texcoord u = 1, welded onto j = 0.
    add_vertex(m.positions[first], 1.0f, float(s / total), u, 0.0, first);
  }
  const uint32_t tip = static_cast<uint32_t>(m.positions.size());
  add_vertex(Vec3(0.0, tube.length, 0.0), 0.5f, 1.0f, tube.length, 0.0, tip);

  const int ring_size = segments + 1;
  auto ring_vertex = [&](int i, int j) { return static_cast<uint32_t>(1 + i * ring_size + j); };
  m.indices.reserve(size_t(6) * segments * rings);
  for (int j = 0; j < segments; ++j) m.indices.insert(m.indices.end(), {0u, ring_vertex(0, j + 1), ring_vertex(0, j)});
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = ring_vertex(i, j), b = ring_vertex(i, j + 1), c = ring_vertex(i + 1, j + 1), d = ring_vertex(i + 1, j);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  for (int j = 0; j < segments; ++j) m.indices.insert(m.indices.end(), {tip, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1)});

  m.joints.resize(nv);
  m.weights.resize(nv);
  for (size_t v = 0; v < nv; ++v) {
    const std::vector<double> w = joint_weights(blends, m.axial[v]);
    std::array<uint8_t, 4> jt{0, 0, 0, 0};
    std::array<float, 4> wt{0.f, 0.f, 0.f, 0.f};
    int slot = 0;
    for (size_t k = 0; k < w.size() && slot < 4; ++k) {
      if (w[k] == 0.0) continue;
      jt[slot] = static_cast<uint8_t>(k);
      wt[slot] = static_cast<float>(w[k]);
      ++slot;
    }
    // Normalise in float: the largest weight takes the rest, so the float sum is 1 to within one
    // rounding (the validator checks the stored floats, not the doubles they came from).
    int big = 0;
    for (int q = 1; q < slot; ++q)
      if (wt[q] > wt[big]) big = q;
    float others = 0.f;
    for (int q = 0; q < slot; ++q)
      if (q != big) others += wt[q];
    wt[big] = 1.0f - others;
    m.joints[v] = jt;
    m.weights[v] = wt;
  }
  return m;
}

std::vector<Vec3> area_weighted_normals(const std::vector<Vec3>& positions, const std::vector<uint32_t>& indices,
                                        const std::vector<uint32_t>& weld) {
  std::vector<Vec3> acc(positions.size(), Vec3::Zero());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Vec3& a = positions[indices[t]];
    const Vec3 n = (positions[indices[t + 1]] - a).cross(positions[indices[t + 2]] - a);  // |n| = 2·area
    for (int c = 0; c < 3; ++c) acc[weld[indices[t + c]]] += n;
  }
  std::vector<Vec3> out(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    const Vec3& n = acc[weld[v]];
    const double len = n.norm();
    out[v] = len > 0.0 ? Vec3(n / len) : Vec3(0.0, 1.0, 0.0);
  }
  return out;
}

}  // namespace tsk::synth
