#include "benchmarks/harness/mann_whitney.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace mubench {

namespace {

// Number of orderings of m x's and n y's for each value of U (pairs with the
// y above the x): f(i, j)[u] = f(i, j - 1)[u - i] (the largest is a y, above
// all i x's) + f(i - 1, j)[u] (the largest is an x, above no y).
std::vector<double> UCounts(std::size_t m, std::size_t n) {
  std::vector<std::vector<double>> row(n + 1, std::vector<double>{1.0});  // f(0, j): U = 0
  for (std::size_t i = 1; i <= m; ++i) {
    std::vector<std::vector<double>> next(n + 1);
    next[0] = {1.0};
    for (std::size_t j = 1; j <= n; ++j) {
      std::vector<double> f(i * j + 1, 0.0);
      const auto& up = row[j];        // f(i - 1, j)
      const auto& left = next[j - 1];  // f(i, j - 1)
      for (std::size_t u = 0; u < up.size(); ++u) f[u] += up[u];
      for (std::size_t u = 0; u < left.size(); ++u) f[u + i] += left[u];
      next[j] = std::move(f);
    }
    row = std::move(next);
  }
  return row[n];
}

}  // namespace

double MannWhitneyGreaterP(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t m = x.size(), n = y.size();
  if (m == 0 || n == 0) return 1.0;
  double u = 0;
  for (double a : x)
    for (double b : y) u += b > a ? 1.0 : b == a ? 0.5 : 0.0;
  // Ties: the sizes of the groups of equal values in the pooled sample.
  std::vector<double> all(x);
  all.insert(all.end(), y.begin(), y.end());
  std::sort(all.begin(), all.end());
  double tie_term = 0;
  bool ties = false;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t k = i;
    while (k < all.size() && all[k] == all[i]) ++k;
    const double t = static_cast<double>(k - i);
    if (t > 1) ties = true;
    tie_term += t * t * t - t;
    i = k;
  }
  if (!ties && m <= 30 && n <= 30) {
    const auto counts = UCounts(m, n);
    double total = 0, tail = 0;
    const auto u_obs = static_cast<std::size_t>(std::llround(u));
    for (std::size_t k = 0; k < counts.size(); ++k) {
      total += counts[k];
      if (k >= u_obs) tail += counts[k];
    }
    return tail / total;
  }
  const double mn = static_cast<double>(m) * static_cast<double>(n), N = static_cast<double>(m + n);
  const double var = mn / 12.0 * ((N + 1) - tie_term / (N * (N - 1)));
  if (!(var > 0)) return 1.0;
  const double z = (u - mn / 2 - 0.5) / std::sqrt(var);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

}  // namespace mubench
