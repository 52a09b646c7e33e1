#pragma once
// The one quantile of the project: the order statistic k = floor(q (n - 1))
// (the lower of the two samples around q; the median of an even count is its
// lower middle), found by selection in O(n), not by sorting.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace mubench {

/// Quantile q in [0, 1] of `v`, reordering `v`; 0 for an empty vector.
inline double QuantileInPlace(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::floor(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// The same on a copy.
inline double Quantile(std::vector<double> v, double q) { return QuantileInPlace(v, q); }

}  // namespace mubench
