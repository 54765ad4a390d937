// The F distribution's tail probabilities, built on the regularized incomplete beta function.
// Upper tails are computed directly (never as 1 - cdf), so p-values of 1e-30 and below keep their
// digits instead of rounding to 0.
#pragma once

namespace tsk::stats {

// log B(a, b) = lgamma(a) + lgamma(b) - lgamma(a + b), for a, b > 0.
double log_beta(double a, double b);

// Regularized incomplete beta I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0 and x in [0, 1], and its
// complement 1 - I_x(a, b) = I_{1-x}(b, a), each evaluated without subtracting from 1.
double beta_inc(double a, double b, double x);
double beta_inc_complement(double a, double b, double x);

// The same pair when both x and y = 1 - x are known to full precision (as in the F tail, where each
// is a ratio of its own): lower = I_x(a, b), upper = 1 - I_x(a, b).
struct BetaTails {
  double lower;
  double upper;
};
BetaTails beta_inc_tails(double a, double b, double x, double y);

// P(F > f) and P(F <= f) for F ~ F(d1, d2), d1, d2 > 0. f <= 0 gives sf = 1; f = +inf gives sf = 0.
double f_sf(double f, double d1, double d2);
double f_cdf(double f, double d1, double d2);

}  // namespace tsk::stats
