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
/// a buffer kept across uses (no allocation once it has grown). Near an end
/// (a high quantile such as the bound's 0.98) it keeps only the values beyond
/// the answer in a heap, so most values cost one comparison; elsewhere it
/// collects them and selects. Equal to QuantileInPlace on the same values.
class StreamQuantile {
 public:
  void Start(std::size_t n, double q) {
    n_ = n;
    buf_.clear();
    if (n == 0) return;
    k_ = static_cast<std::size_t>(std::floor(std::clamp(q, 0.0, 1.0) * static_cast<double>(n - 1)));
    // The k-th smallest is the smallest of the n - k largest, or the largest
    // of the k + 1 smallest: keep whichever side is small.
    high_ = n - k_ <= k_ + 1;
    keep_ = high_ ? n - k_ : k_ + 1;
    if (keep_ > n / 8 + 1) keep_ = 0;  // near the middle: collect and select
    buf_.reserve(keep_ ? keep_ : n);
  }
  void Push(double x) {
    if (keep_ == 0) {
      buf_.push_back(x);
    } else if (buf_.size() < keep_) {
      buf_.push_back(x);
      if (high_) std::push_heap(buf_.begin(), buf_.end(), std::greater<double>());
      else std::push_heap(buf_.begin(), buf_.end());
    } else if (high_ ? x > buf_.front() : x < buf_.front()) {
      if (high_) {
        std::pop_heap(buf_.begin(), buf_.end(), std::greater<double>());
        buf_.back() = x;
        std::push_heap(buf_.begin(), buf_.end(), std::greater<double>());
      } else {
        std::pop_heap(buf_.begin(), buf_.end());
        buf_.back() = x;
        std::push_heap(buf_.begin(), buf_.end());
      }
    }
  }
  /// The quantile of the n values pushed; 0 when n is 0.
  double Value() {
    if (n_ == 0) return 0.0;
    if (keep_ != 0) return buf_.front();
    std::nth_element(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(k_), buf_.end());
    return buf_[k_];
  }

 private:
  std::vector<double> buf_;
  std::size_t n_ = 0, k_ = 0, keep_ = 0;
  bool high_ = false;
};

}  // namespace mubench
