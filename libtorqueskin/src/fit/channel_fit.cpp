#include "fit/channel_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "fit/alternating_fit.h"
#include "fit/blend_polynomial.h"
#include "fit/example_blend_weights.h"
#include "util/parallel.h"

namespace tsk {

namespace {

using Index = Eigen::Index;

// The ridge solve operator of the block design [X, w_S0 ∘ X, w_S1 ∘ X, ...] (n × (|S| + 1)·F):
// coefficients = G · Y. As predictor_pair_operator: λ = ridge · ‖X‖²_F / F on every coefficient but
// each block's constant, by a complete orthogonal decomposition of the augmented system.
MatX block_operator(const MatX& X, const MatX& W, const std::vector<int>& S, double ridge) {
  const Index n = X.rows(), F = X.cols(), B = static_cast<Index>(S.size()) + 1;
  MatX Z(n, B * F);
  for (Index i = 0; i < n; ++i) {
    Z.row(i).head(F) = X.row(i);
    for (Index b = 1; b < B; ++b) Z.row(i).segment(b * F, F) = W(i, S[static_cast<size_t>(b - 1)]) * X.row(i);
  }
  if (!Z.allFinite()) throw Error("the several-channel fit: the features or weights contain NaN or infinity");
  const double root = std::sqrt(ridge * X.squaredNorm() / static_cast<double>(F));
  MatX A = MatX::Zero(n + B * (F - 1), B * F);
  A.topRows(n) = Z;
  for (Index j = 0, row = n; j < B * F; ++j)
    if (j % F != F - 1) A(row++, j) = root;
  MatX rhs = MatX::Zero(A.rows(), n);
  rhs.topRows(n).setIdentity();
  return Eigen::CompleteOrthogonalDecomposition<MatX>(A).solve(rhs);
}

// Triangle k's targets: nt × 9 (rows 0–2 rotation, 3–8 scale/shear).
MatX triangle_targets(const ChannelFitInput& in, size_t k) {
  MatX Y(in.nt, 9);
  for (size_t t = 0; t < in.nt; ++t) {
    const GradientSample& g = in.samples[k * in.nt + t];
    Y.row(static_cast<Index>(t)).head(3) = g.r.transpose();
    Y.row(static_cast<Index>(t)).tail(6) = g.s.transpose();
  }
  return Y;
}

// The solve operators of one channel set: rotation rows with W_r, scale/shear rows with W_s.
struct GroupOperators {
  MatX rot, scale;
};

// One fitted triangle: A (9 × F) and its channels' B (9 × F each, in the order of its set).
void solve_triangle(const GroupOperators& op, const MatX& Y, Index F, size_t channels, MatX& A, std::vector<MatX>& B) {
  const MatX Cr = op.rot * Y.leftCols(3), Cs = op.scale * Y.rightCols(6);  // (|S| + 1)F × rows
  A.resize(9, F);
  A.topRows(3) = Cr.topRows(F).transpose();
  A.bottomRows(6) = Cs.topRows(F).transpose();
  B.resize(channels);
  for (size_t b = 0; b < channels; ++b) {
    B[b].resize(9, F);
    B[b].topRows(3) = Cr.middleRows(static_cast<Index>(b + 1) * F, F).transpose();
    B[b].bottomRows(6) = Cs.middleRows(static_cast<Index>(b + 1) * F, F).transpose();
  }
}

// Each channel's triangles (positions in active_triangles), by a screening regression per triangle:
// its targets on [the joints' linear angle terms, τ̂_1 … τ̂_K, 1] (few columns, so well determined even
// where the full quadratic design with every channel is not). Channel k's coefficients c_kt (9 rows)
// are its torque effect on triangle t; the triangle is the channel's when the effect is significant,
// ‖c_kt‖² ≥ kChannelSignificance · σ_t² · v_kk (σ_t² the residual variance per row, v_kk the
// coefficient's variance factor; about a 99.9% χ²₉ bound), and reaches kChannelRegionFraction of the
// channel's largest. The regions then grow by one ring of active triangles.
std::vector<std::vector<uint32_t>> channel_regions(const ChannelFitInput& in, const FitOptions& opt, int threads, const TorqueModel& m) {
  const size_t na = m.active_triangles.size(), K = m.channels.size();
  const Index n = in.X.rows(), J = static_cast<Index>(m.feature_nodes.size());
  const Index cols = 3 * J + static_cast<Index>(K) + 1;
  MatX Z(n, cols);
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < J; ++j) Z.block(i, 3 * j, 1, 3) = in.X.block(i, TorqueModel::kTermsPerJoint * j, 1, 3);
    for (Index k = 0; k < static_cast<Index>(K); ++k) Z(i, 3 * J + k) = in.tau_hat(i, k);
    Z(i, cols - 1) = 1.0;
  }
  // Ridge on the angle terms only (relative, as the predictors'), so the torque columns stay unbiased.
  MatX gram = Z.transpose() * Z;
  const double lambda = opt.ridge * Z.leftCols(3 * J).squaredNorm() / std::max<double>(1.0, static_cast<double>(3 * J));
  for (Index c = 0; c < 3 * J; ++c) gram(c, c) += lambda;
  const MatX inverse = gram.ldlt().solve(MatX::Identity(cols, cols));
  const MatX G = inverse * Z.transpose();  // cols × n
  const double dof = static_cast<double>(std::max<Index>(n - cols, 1));
  std::vector<double> effect(na * K, 0.0);
  std::vector<uint8_t> significant(na * K, 0);
  parallel_for(na, threads, [&](size_t t) {
    const MatX Y = triangle_targets(in, t);
    const MatX C = G * Y;  // cols × 9
    const double sigma2 = (Y - Z * C).squaredNorm() / (9.0 * dof);
    for (size_t k = 0; k < K; ++k) {
      const Index row = 3 * J + static_cast<Index>(k);
      const double e2 = C.row(row).squaredNorm();
      effect[t * K + k] = std::sqrt(e2);
      significant[t * K + k] = n > cols ? e2 >= kChannelSignificance * sigma2 * inverse(row, row) : 1;
    }
  });
  // Active triangles sharing a vertex, for the rings' growth.
  std::vector<std::vector<uint32_t>> at_vertex(m.welded_count());
  for (size_t t = 0; t < na; ++t)
    for (uint32_t v : m.triangles[m.active_triangles[t]]) at_vertex[v].push_back(static_cast<uint32_t>(t));
  std::vector<std::vector<uint32_t>> regions(K);
  for (size_t k = 0; k < K; ++k) {
    double peak = 0.0;
    for (size_t t = 0; t < na; ++t)
      if (significant[t * K + k]) peak = std::max(peak, effect[t * K + k]);
    std::vector<uint8_t> grown(na, 0);
    for (size_t t = 0; t < na; ++t) grown[t] = peak > 0.0 && significant[t * K + k] && effect[t * K + k] >= kChannelRegionFraction * peak;
    for (int ring = 0; ring < kChannelRegionRings; ++ring) {
      std::vector<uint8_t> next = grown;
      for (size_t t = 0; t < na; ++t)
        if (grown[t])
          for (uint32_t v : m.triangles[m.active_triangles[t]])
            for (uint32_t u : at_vertex[v]) next[u] = 1;
      grown.swap(next);
    }
    for (size_t t = 0; t < na; ++t)
      if (grown[t]) regions[k].push_back(static_cast<uint32_t>(t));
  }
  return regions;
}

// Per active triangle, the channels covering it (ascending), from the channels' triangle lists.
std::vector<std::vector<int>> channels_per_triangle(const TorqueModel& m) {
  std::vector<std::vector<int>> S(m.active_triangles.size());
  for (size_t k = 0; k < m.channels.size(); ++k)
    for (uint32_t t : m.channels[k].triangles) S[t].push_back(static_cast<int>(k));
  return S;
}

// Where triangle t sits in channel k's list (-1: not covered), for every channel.
std::vector<std::vector<int32_t>> slot_of(const TorqueModel& m) {
  std::vector<std::vector<int32_t>> slot(m.channels.size(), std::vector<int32_t>(m.active_triangles.size(), -1));
  for (size_t k = 0; k < m.channels.size(); ++k)
    for (size_t i = 0; i < m.channels[k].triangles.size(); ++i) slot[k][m.channels[k].triangles[i]] = static_cast<int32_t>(i);
  return slot;
}

// Step (a): A on every active triangle and each B_k on its triangles, given the weights.
void fit_predictors(const ChannelFitInput& in, const MatX& Wr, const MatX& Ws, const FitOptions& opt, int threads,
                    const std::vector<std::vector<int>>& S, const std::vector<std::vector<int32_t>>& slot, TorqueModel& m) {
  const size_t na = m.active_triangles.size();
  const Index F = in.X.cols();
  std::map<std::vector<int>, GroupOperators> ops;
  for (const auto& set : S)
    if (!ops.count(set)) ops[set] = GroupOperators{block_operator(in.X, Wr, set, opt.ridge), block_operator(in.X, Ws, set, opt.ridge)};
  m.predictor_min.assign(static_cast<size_t>(9 * F) * na, 0.f);
  for (TorqueChannel& c : m.channels) c.predictor_delta.assign(static_cast<size_t>(9 * F) * c.triangles.size(), 0.f);
  parallel_for(na, threads, [&](size_t t) {
    MatX A;
    std::vector<MatX> B;
    solve_triangle(ops.at(S[t]), triangle_targets(in, t), F, S[t].size(), A, B);
    for (Index r = 0; r < 9; ++r)
      for (Index f = 0; f < F; ++f) m.predictor_min[(9 * t + r) * F + f] = static_cast<float>(A(r, f));
    for (size_t b = 0; b < S[t].size(); ++b) {
      TorqueChannel& c = m.channels[S[t][b]];
      const size_t i = static_cast<size_t>(slot[S[t][b]][t]);
      for (Index r = 0; r < 9; ++r)
        for (Index f = 0; f < F; ++f) c.predictor_delta[(9 * i + r) * F + f] = static_cast<float>(B[b](r, f));
    }
  });
}

// Step (b) for example i, and its share of the objective at the current weights: the K × K normal
// equations of Σ_t a_t ‖y_ti − A_t x_i − Σ_k w_k B_kt x_i‖² for the rotation and the scale/shear rows.
struct ExampleWeights {
  VecX w_r, w_s;
  double objective = 0.0;
};

ExampleWeights example_weights(const ChannelFitInput& in, size_t i, const MatX& Wr, const MatX& Ws, const std::vector<std::vector<int>>& S,
                               const std::vector<std::vector<int32_t>>& slot, const TorqueModel& m) {
  const size_t na = m.active_triangles.size(), K = m.channels.size();
  const Index F = in.X.cols();
  const VecX xi = in.X.row(static_cast<Index>(i)).transpose();
  const double* x = xi.data();
  MatX Mr = MatX::Zero(K, K), Ms = MatX::Zero(K, K);
  VecX vr = VecX::Zero(K), vs = VecX::Zero(K);
  ExampleWeights out;
  double u[kMaxTorqueChannels][9];  // B_kt x_i for the triangle's channels
  for (size_t t = 0; t < na; ++t) {
    const GradientSample& g = in.samples[t * in.nt + i];
    double resid[9];
    const float* A = &m.predictor_min[static_cast<size_t>(9 * F) * t];
    for (int r = 0; r < 9; ++r) {
      double a = 0.0;
      for (Index f = 0; f < F; ++f) a += static_cast<double>(A[r * F + f]) * x[f];
      resid[r] = (r < 3 ? g.r[r] : g.s[r - 3]) - a;
    }
    const size_t nb = S[t].size();
    for (size_t b = 0; b < nb; ++b) {
      const TorqueChannel& c = m.channels[S[t][b]];
      const float* B = &c.predictor_delta[static_cast<size_t>(9 * F) * static_cast<size_t>(slot[S[t][b]][t])];
      for (int r = 0; r < 9; ++r) {
        double a = 0.0;
        for (Index f = 0; f < F; ++f) a += static_cast<double>(B[r * F + f]) * x[f];
        u[b][r] = a;
      }
    }
    const double area = m.area[t];
    double cur[9];
    for (int r = 0; r < 9; ++r) cur[r] = resid[r];
    for (size_t b = 0; b < nb; ++b) {
      const int k = S[t][b];
      for (int r = 0; r < 9; ++r) cur[r] -= (r < 3 ? Wr(static_cast<Index>(i), k) : Ws(static_cast<Index>(i), k)) * u[b][r];
      for (size_t c2 = 0; c2 < nb; ++c2) {
        const int l = S[t][c2];
        double dr = 0.0, ds = 0.0;
        for (int r = 0; r < 3; ++r) dr += u[b][r] * u[c2][r];
        for (int r = 3; r < 9; ++r) ds += u[b][r] * u[c2][r];
        Mr(k, l) += area * dr;
        Ms(k, l) += area * ds;
      }
      double er = 0.0, es = 0.0;
      for (int r = 0; r < 3; ++r) er += u[b][r] * resid[r];
      for (int r = 3; r < 9; ++r) es += u[b][r] * resid[r];
      vr(k) += area * er;
      vs(k) += area * es;
    }
    for (int r = 0; r < 9; ++r) out.objective += area * cur[r] * cur[r];
  }
  // A channel that barely moves this example's triangles keeps its torque as its weight (a small
  // ridge towards τ̂), then the weights are bounded as the one-channel fit bounds them.
  auto solve = [&](MatX M, VecX v) {
    const double scale = std::max(M.diagonal().maxCoeff(), 1e-300);
    for (size_t k = 0; k < K; ++k) {
      M(k, k) += 1e-9 * scale;
      v(k) += 1e-9 * scale * in.tau_hat(static_cast<Index>(i), static_cast<Index>(k));
    }
    VecX w = M.ldlt().solve(v);
    for (Index k = 0; k < w.size(); ++k) w(k) = std::isfinite(w(k)) ? std::clamp(w(k), kBlendWeightLow, kBlendWeightHigh) : 0.0;
    return w;
  };
  out.w_r = solve(Mr, vr);
  out.w_s = solve(Ms, vs);
  return out;
}

struct WeightsPass {
  MatX w_r, w_s;
  double objective = 0.0;
};

WeightsPass weights_pass(const ChannelFitInput& in, const MatX& Wr, const MatX& Ws, int threads, const std::vector<std::vector<int>>& S,
                         const std::vector<std::vector<int32_t>>& slot, const TorqueModel& m) {
  std::vector<ExampleWeights> per(in.nt);
  parallel_for(in.nt, threads, [&](size_t i) { per[i] = example_weights(in, i, Wr, Ws, S, slot, m); });
  WeightsPass p{MatX(in.nt, m.channels.size()), MatX(in.nt, m.channels.size()), 0.0};
  for (size_t i = 0; i < in.nt; ++i) {
    p.w_r.row(static_cast<Index>(i)) = per[i].w_r.transpose();
    p.w_s.row(static_cast<Index>(i)) = per[i].w_s.transpose();
    p.objective += per[i].objective;
  }
  return p;
}

size_t distinct_count(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return static_cast<size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

std::vector<double> column(const MatX& M, size_t k) {
  std::vector<double> c(static_cast<size_t>(M.rows()));
  for (Index i = 0; i < M.rows(); ++i) c[static_cast<size_t>(i)] = M(i, static_cast<Index>(k));
  return c;
}

}  // namespace

ChannelFitResult fit_channels_alternating(const ChannelFitInput& in, const FitOptions& opt, int threads, TorqueModel& m) {
  const size_t K = m.channels.size();
  const std::vector<std::vector<uint32_t>> regions = channel_regions(in, opt, threads, m);
  for (size_t k = 0; k < K; ++k) m.channels[k].triangles = regions[k];
  const std::vector<std::vector<int>> S = channels_per_triangle(m);
  const std::vector<std::vector<int32_t>> slot = slot_of(m);

  ChannelFitResult result;
  std::vector<std::vector<double>> f_r(K, {0.0, 1.0}), f_s(K, {0.0, 1.0});  // f(τ̂) = τ̂ to start
  MatX Wr(in.nt, K), Ws(in.nt, K);
  std::vector<float> best_a;
  std::vector<std::vector<float>> best_b(K);
  double best = std::numeric_limits<double>::infinity();
  for (int it = 0; it < in.max_passes; ++it) {
    for (size_t i = 0; i < in.nt; ++i)
      for (size_t k = 0; k < K; ++k) {
        Wr(static_cast<Index>(i), static_cast<Index>(k)) =
            evaluate_blend_polynomial(f_r[k], in.tau_hat(static_cast<Index>(i), static_cast<Index>(k)));
        Ws(static_cast<Index>(i), static_cast<Index>(k)) =
            evaluate_blend_polynomial(f_s[k], in.tau_hat(static_cast<Index>(i), static_cast<Index>(k)));
      }
    fit_predictors(in, Wr, Ws, opt, threads, S, slot, m);  // (a)
    const WeightsPass pass = weights_pass(in, Wr, Ws, threads, S, slot, m);
    result.objective.push_back(pass.objective);
    const bool small_step = !(pass.objective < best * (1.0 - kAlternatingTolerance));
    if (pass.objective < best) {
      best = pass.objective;
      best_a = m.predictor_min;
      for (size_t k = 0; k < K; ++k) best_b[k] = m.channels[k].predictor_delta;
    }
    if (small_step) {
      result.converged = true;
      break;
    }
    for (size_t k = 0; k < K; ++k) {  // (b) done by the pass, (c) here
      const std::vector<double> tau = column(in.tau_hat, k);
      const int degree = std::min<int>(kAlternatingBlendDegree, static_cast<int>(distinct_count(tau)) - 1);
      f_r[k] = fit_pinned_blend_polynomial(tau, column(pass.w_r, k), degree);
      f_s[k] = fit_pinned_blend_polynomial(tau, column(pass.w_s, k), degree);
    }
  }
  if (best_a.empty())
    throw Error("the several-channel fit of predictors and blend weights gives no finite objective; the examples' shapes or poses are " +
                std::string("degenerate (check them with `torqueskin inspect`)"));
  m.predictor_min = std::move(best_a);
  for (size_t k = 0; k < K; ++k) m.channels[k].predictor_delta = std::move(best_b[k]);
  const WeightsPass kept = weights_pass(in, Wr, Ws, threads, S, slot, m);
  result.w_r = kept.w_r;
  result.w_s = kept.w_s;
  return result;
}

}  // namespace tsk
