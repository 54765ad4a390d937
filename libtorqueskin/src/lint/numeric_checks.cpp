#include "lint/numeric_checks.h"

#include <algorithm>
#include <cmath>

namespace tsk::lint {

namespace {

// The factor test of numeric_checks.h for one probe vector z (in the permuted order).
double factor_residual(const TorqueModel& m, const std::vector<int32_t>& free_index, const std::vector<double>& z, size_t& worst_row) {
  const size_t n = m.factor_n;
  // w = Pᵀ z, u = L_ff w and |L_ff||w|, straight from the triangles.
  std::vector<double> w(n), u(n, 0.0), ua(n, 0.0);
  for (size_t i = 0; i < n; ++i) w[m.factor_perm[i]] = z[i];
  for (size_t k = 0; k < m.active_triangles.size(); ++k) {
    const Triangle& t = m.triangles[m.active_triangles[k]];
    const double a = m.area[k];
    for (int i = 0; i < 3; ++i) {
      const int32_t fi = free_index[t[i]];
      if (fi < 0) continue;
      u[fi] += 2 * a * w[fi];
      ua[fi] += 2 * a * std::abs(w[fi]);
      for (int j = 0; j < 3; ++j) {
        const int32_t fj = j == i ? -1 : free_index[t[j]];
        if (fj < 0) continue;
        u[fi] -= a * w[fj];
        ua[fi] += a * std::abs(w[fj]);
      }
    }
  }
  // t = Lᵀ z and |Lᵀ||z|, then L t and |L| (|Lᵀ||z|).
  std::vector<double> tz(n, 0.0), ta(n, 0.0), y(n, 0.0), ya(n, 0.0);
  for (size_t j = 0; j < n; ++j)
    for (uint32_t e = m.factor_col_ptr[j]; e < m.factor_col_ptr[j + 1]; ++e) {
      const double l = m.factor_values[e];
      tz[j] += l * z[m.factor_row_index[e]];
      ta[j] += std::abs(l) * std::abs(z[m.factor_row_index[e]]);
    }
  for (size_t j = 0; j < n; ++j)
    for (uint32_t e = m.factor_col_ptr[j]; e < m.factor_col_ptr[j + 1]; ++e) {
      const double l = m.factor_values[e];
      y[m.factor_row_index[e]] += l * tz[j];
      ya[m.factor_row_index[e]] += std::abs(l) * ta[j];
    }
  double worst = 0;
  worst_row = 0;
  for (size_t i = 0; i < n; ++i) {
    const double scale = ya[i] + ua[m.factor_perm[i]];
    const double ratio = std::abs(y[i] - u[m.factor_perm[i]]) / std::max(scale, 1e-300);
    if (!(ratio <= worst)) {  // NaN counts as worst
      worst = std::isnan(ratio) ? INFINITY : ratio;
      worst_row = i;
    }
  }
  return worst;
}

}  // namespace

NumericFindings check_model_numbers(const ExtensionFinding& f, Collector& report) {
  NumericFindings out;
  const TorqueModel& m = f.model;
  if (!f.surface_ok || !f.poisson_ok) return out;
  const std::string pp = pointer_join(f.pointer, "poisson");
  if (!f.factor_ok || m.factor_n != m.free_vertices.size()) return out;
  std::vector<int32_t> free_index(m.welded_count(), -1);
  for (size_t i = 0; i < m.free_vertices.size(); ++i) free_index[m.free_vertices[i]] = static_cast<int32_t>(i);
  // Two deterministic probes: smooth positive, and alternating signs.
  const size_t n = m.factor_n;
  std::vector<double> z1(n), z2(n);
  for (size_t i = 0; i < n; ++i) {
    z1[i] = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(i));
    z2[i] = ((i * 2654435761u) >> 7) & 1 ? 1.0 : -0.75;
  }
  size_t row1 = 0, row2 = 0;
  const double r1 = factor_residual(m, free_index, z1, row1), r2 = factor_residual(m, free_index, z2, row2);
  out.factor_checked = true;
  out.factor_residual = std::max(r1, r2);
  if (!(out.factor_residual <= kFactorTolerance)) {
    const size_t row = r1 >= r2 ? row1 : row2;
    const uint32_t fv = m.factor_perm[row];
    report.add("TSK_FACTOR_MISMATCH", pointer_join(pp, "factor"),
               "L*L^T does not equal P*L_ff*P^T rebuilt from restPositions, areas, triangles and freeVertices: row " + std::to_string(row) +
                   " (free vertex " + std::to_string(fv) + ", welded " + std::to_string(m.free_vertices[fv]) + ") is off by " +
                   std::to_string(out.factor_residual) + " of its magnitude (float32 rounding gives ~1e-7; tolerance 1e-5).");
  }
  return out;
}

}  // namespace tsk::lint
