#pragma once
// The one quantile of the project: the order statistic k = floor(q (n - 1))
// (the lower of the two samples around q; the median of an even count is its
// lower middle), found by selection in O(n), not by sorting.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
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

/// The same order statistic of a stream of `n` values pushed one by one, in
/// a buffer kept across uses (no allocation once it has grown), selected in
/// O(n) at the end. (A heap of the values beyond a high quantile costs one
/// comparison per value only on unordered data; the windows here are time
/// series whose force ratios ramp, so most values would enter the heap, and
/// measured, selection was faster.) Equal to QuantileInPlace on the same values.
class StreamQuantile {
 public:
  void Start(std::size_t n, double q) {
    n_ = n;
    q_ = q;
    buf_.clear();
    buf_.reserve(n);
  }
  void Push(double x) { buf_.push_back(x); }
  /// The quantile of the values pushed; 0 when none.
  double Value() { return QuantileInPlace(buf_, q_); }

 private:
  std::vector<double> buf_;
  std::size_t n_ = 0;
  double q_ = 0;
};

}  // namespace mubench
