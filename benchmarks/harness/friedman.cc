#include "benchmarks/harness/friedman.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mubench {

namespace {

// The continued fraction of I_x(a, b) (converges fast for x < (a + 1) / (a + b + 2)).
double BetaFraction(double a, double b, double x) {
  constexpr double tiny = 1e-300, eps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double mm = m;
    // Even step.
    double num = mm * (b - mm) * x / ((a + 2 * mm - 1) * (a + 2 * mm));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    if (std::abs(d) < tiny) d = tiny;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    num = -(a + mm) * (a + b + mm) * x / ((a + 2 * mm) * (a + 2 * mm + 1));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    if (std::abs(d) < tiny) d = tiny;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0 && b > 0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // The symmetry I_x(a, b) = 1 - I_{1-x}(b, a) keeps the fraction where it converges.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaFraction(a, b, x) / a;
  return 1.0 - front * BetaFraction(b, a, 1.0 - x) / b;
}

double FUpperTail(double f, double d1, double d2) {
  if (std::isnan(f) || !(d1 > 0 && d2 > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (f <= 0) return 1.0;
  if (std::isinf(f)) return 0.0;
  return RegularizedIncompleteBeta(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
}

double NormalRangeCdf(double q, std::size_t k) {
  if (k < 2) return 1.0;
  if (!(q > 0)) return 0.0;
  // The integrand vanishes beyond |z| = 9; Simpson's rule on 3600 intervals.
  constexpr int intervals = 3600;
  constexpr double lo = -9.0, hi = 9.0;
  const double h = (hi - lo) / intervals;
  const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * M_PI);
  auto f = [&](double z) { return inv_sqrt_2pi * std::exp(-0.5 * z * z) * std::pow(Phi(z + q) - Phi(z), static_cast<double>(k - 1)); };
  double sum = f(lo) + f(hi);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(lo + i * h);
  return std::min(1.0, static_cast<double>(k) * sum * h / 3.0);
}

double NemenyiQ(std::size_t k, double alpha) {
  if (k < 2) return std::numeric_limits<double>::quiet_NaN();
  // Bisection on the range's CDF (increasing in q).
  double lo = 0.0, hi = 12.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (NormalRangeCdf(mid, k) < 1.0 - alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / std::sqrt(2.0);
}

double NemenyiCriticalDifference(std::size_t k, std::size_t n_blocks, double alpha) {
  if (k < 2 || n_blocks == 0) return std::numeric_limits<double>::quiet_NaN();
  const double kk = static_cast<double>(k);
  return NemenyiQ(k, alpha) * std::sqrt(kk * (kk + 1.0) / (6.0 * static_cast<double>(n_blocks)));
}

FriedmanResult Friedman(const std::vector<std::vector<double>>& values, double tie) {
  FriedmanResult r;
  if (values.size() < 2 || values[0].size() < 2) return r;
  const std::size_t k = values[0].size(), n = values.size();
  r.k = k;
  r.n = n;
  r.mean_rank.assign(k, 0.0);
  double tie_sum = 0;  // sum over blocks and tie groups of t^3 - t
  for (const auto& block : values) {
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return block[a] > block[b]; });
    for (std::size_t i = 0; i < k;) {
      std::size_t j = i;
      while (j + 1 < k && std::abs(block[order[j + 1]] - block[order[i]]) <= tie) ++j;
      const double mid = 0.5 * static_cast<double>(i + j) + 1.0;
      for (std::size_t x = i; x <= j; ++x) r.mean_rank[order[x]] += mid;
      const double t = static_cast<double>(j - i + 1);
      tie_sum += t * t * t - t;
      i = j + 1;
    }
  }
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  double sum_sq = 0;
  for (auto& m : r.mean_rank) {
    m /= nn;
    sum_sq += m * m;
  }
  const double chi2 = 12.0 * nn / (kk * (kk + 1.0)) * (sum_sq - kk * (kk + 1.0) * (kk + 1.0) / 4.0);
  const double correction = 1.0 - tie_sum / (nn * (kk * kk * kk - kk));
  r.chi2 = correction > 0 ? chi2 / correction : 0.0;
  r.df1 = kk - 1.0;
  r.df2 = (kk - 1.0) * (nn - 1.0);
  const double den = nn * (kk - 1.0) - r.chi2;
  r.iman_davenport = den > 0 ? (nn - 1.0) * r.chi2 / den : std::numeric_limits<double>::infinity();
  r.p = r.chi2 > 0 ? FUpperTail(r.iman_davenport, r.df1, r.df2) : 1.0;
  return r;
}

}  // namespace mubench
