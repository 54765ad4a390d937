#include "stats/f_distribution.h"

#include <torqueskin/types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace tsk::stats {
namespace {

// The continued fraction of I_x(a, b) (the classic expansion whose terms alternate between
//   d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1))  and  d_{2m} = m(b-m) x / ((a+2m-1)(a+2m)) ),
// K = 1 / (1 + d1 / (1 + d2 / (1 + ...))), evaluated with the modified Lentz method. It converges
// quickly for x < (a+1)/(a+b+2), roughly in O(sqrt(max(a, b))) terms; callers swap (a,b,x) otherwise.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;  // stands in for an exact zero denominator
  constexpr double kEps = 1e-16;
  constexpr int kMaxTerms = 10000000;
  // Lentz on f = 1 + d1/(1 + d2/(1 + ...)); the answer is 1/f.
  double f = 1.0;
  double c = 1.0;
  double d = 0.0;
  for (int j = 1; j <= kMaxTerms; ++j) {
    double dj;
    if (j % 2 == 1) {
      const int half = (j - 1) / 2;  // j odd: exact
      const double m = half;
      dj = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    } else {
      const int half = j / 2;  // j even: exact
      const double m = half;
      dj = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    }
    d = 1.0 + dj * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + dj / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = c * d;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) return 1.0 / f;
  }
  throw Error("incomplete beta: the continued fraction did not converge for a=" + std::to_string(a) + ", b=" + std::to_string(b) +
              ", x=" + std::to_string(x));
}

void check_shape(double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b))
    throw Error("incomplete beta: the shape parameters must be finite and positive (got a=" + std::to_string(a) +
                ", b=" + std::to_string(b) + ")");
}

// Stirling's correction δ(x) = lgamma(x) - [(x - 1/2) log x - x + log(2π)/2]. Its asymptotic series
// is accurate to ~1e-14 from x = 10 on; below that the difference is formed directly.
double stirling_correction(double x) {
  constexpr double kHalfLog2Pi = 0.91893853320467274178;
  if (x < 10.0) return std::lgamma(x) - ((x - 0.5) * std::log(x) - x + kHalfLog2Pi);
  const double r = 1.0 / x, r2 = r * r;
  return r * (1.0 / 12 - r2 * (1.0 / 360 - r2 * (1.0 / 1260 - r2 * (1.0 / 1680 - r2 / 1188))));
}

}  // namespace

// lgamma(a) + lgamma(b) - lgamma(a + b) loses ~|lgamma| * 1e-16 to cancellation (1e-11 for the
// F tests' d2/2 ~ 1e4); past 10 the Stirling form keeps the large, cancelling parts analytic.
double log_beta(double a, double b) {
  constexpr double kHalfLog2Pi = 0.91893853320467274178;
  const double big = std::max(a, b), small = std::min(a, b), sum = a + b;
  if (big < 10.0) return std::lgamma(a) + std::lgamma(b) - std::lgamma(sum);
  // (big - 1/2) log(big / sum) via log1p, the accurate form for the larger share.
  const double big_part = (big - 0.5) * std::log1p(-small / sum);
  if (small < 10.0)
    return std::lgamma(small) + big_part - small * std::log(sum) + small + stirling_correction(big) - stirling_correction(sum);
  return kHalfLog2Pi - 0.5 * std::log(sum) + big_part + (small - 0.5) * std::log(small / sum) + stirling_correction(a) +
         stirling_correction(b) - stirling_correction(sum);
}

BetaTails beta_inc_tails(double a, double b, double x, double y) {
  check_shape(a, b);
  if (std::isnan(x) || std::isnan(y)) throw Error("incomplete beta: x is not a number");
  if (x <= 0.0) return {0.0, 1.0};
  if (y <= 0.0) return {1.0, 0.0};
  // x^a y^b / B(a,b) in logs: the factors alone under- or overflow long before their product does.
  // The logs come from whichever of x, y is the small one, whose digits are all significant.
  const double log_x = x > 0.5 ? std::log1p(-y) : std::log(x);
  const double log_y = y > 0.5 ? std::log1p(-x) : std::log(y);
  const double front = std::exp(a * log_x + b * log_y - log_beta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) {
    // Here I_x(a,b) is at most about one half, so 1 - lower loses nothing.
    const double lower = front * beta_continued_fraction(a, b, x) / a;
    return {lower, 1.0 - lower};
  }
  // Symmetric case: 1 - I_x(a,b) = I_y(b,a), the small one, computed directly.
  const double upper = front * beta_continued_fraction(b, a, y) / b;
  return {1.0 - upper, upper};
}

double beta_inc(double a, double b, double x) {
  if (x < 0.0 || x > 1.0) throw Error("incomplete beta: x must lie in [0, 1] (got " + std::to_string(x) + ")");
  return beta_inc_tails(a, b, x, 1.0 - x).lower;
}

double beta_inc_complement(double a, double b, double x) {
  if (x < 0.0 || x > 1.0) throw Error("incomplete beta: x must lie in [0, 1] (got " + std::to_string(x) + ")");
  return beta_inc_tails(a, b, x, 1.0 - x).upper;
}

namespace {

// With r = d1 f / d2: P(F > f) = I_{1/(1+r)}(d2/2, d1/2). Both arguments are formed as their own
// ratios so neither tail suffers cancellation.
BetaTails f_tails(double f, double d1, double d2) {
  if (!(d1 > 0.0) || !(d2 > 0.0))
    throw Error("F distribution: the degrees of freedom must be positive (got " + std::to_string(d1) + ", " + std::to_string(d2) + ")");
  if (std::isnan(f)) throw Error("F distribution: the statistic is not a number");
  if (f <= 0.0) return {1.0, 0.0};  // {sf, cdf}
  const double r = d1 * f / d2;
  if (!std::isfinite(r)) return {0.0, 1.0};
  const double x = 1.0 / (1.0 + r);
  const double y = r / (1.0 + r);
  const BetaTails t = beta_inc_tails(d2 / 2.0, d1 / 2.0, x, y);
  return {t.lower, t.upper};
}

}  // namespace

double f_sf(double f, double d1, double d2) { return f_tails(f, d1, d2).lower; }
double f_cdf(double f, double d1, double d2) { return f_tails(f, d1, d2).upper; }

}  // namespace tsk::stats
