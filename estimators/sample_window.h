#pragma once
// The sliding window of the estimators that keep their own (trail,
// slip_slope): the usable terms of the last `window` samples in time order,
// a fit due every `step` samples once `min_samples` usable ones are in, and
// a restart at a source's discontinuity or a detected road change.
#include <cstddef>
#include <string>
#include <vector>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "core/stopwatch.h"

namespace mubench {

/// The two-sided 90 % normal quantile: a 90 % interval is +- kZ90 sigma.
inline constexpr double kZ90 = 1.6448536269514722;

struct WindowCadence {
  int window = 1000;      ///< samples per window
  int step = 250;         ///< samples between fits
  int min_samples = 100;  ///< usable samples a window needs for a fit

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// One update's estimate: the last one with its per-update flags cleared,
/// or, when a fit is `due`, what `solve()` returns (the change test and the
/// fit), timed as the update's solve.
template <class Solve>
void NextEstimate(MuEstimate* last, bool due, std::size_t skipped, const Solve& solve) {
  last->fresh = last->solved = false;
  last->solve_ns = last->fit_ns = 0;
  last->solve_cpu_ns = NAN;
  if (due) {
    SolveTimer timer;
    *last = solve();
    timer.Stop(&last->solve_ns, &last->solve_cpu_ns);
    last->fit_ns = last->solve_ns;
  }
  last->samples_skipped = skipped;
}

template <class Term>
class SampleWindow {
 public:
  void Reset() {
    terms_.clear();
    at_.clear();
    head_ = 0;
    count_ = since_fit_ = 0;
    skipped_ = 0;
  }
  /// Takes one sample: `term` when `usable`, else it is counted as skipped; a
  /// discontinuity drops what came before. True when a fit is due (and the
  /// step count restarts).
  bool Add(bool usable, const Term& term, bool discontinuity, const WindowCadence& c) {
    if (discontinuity) {
      terms_.clear();
      at_.clear();
      head_ = 0;
      since_fit_ = 0;
    }
    const long long i = count_++;
    if (usable) {
      terms_.push_back(term);
      at_.push_back(i);
    } else {
      ++skipped_;
    }
    // What left the window is dropped lazily, in blocks (the front of a vector).
    while (head_ < at_.size() && at_[head_] <= i - c.window) ++head_;
    if (head_ >= 256) Compact();
    if (++since_fit_ < c.step || size() < static_cast<std::size_t>(c.min_samples)) return false;
    since_fit_ = 0;
    return true;
  }
  /// The window's terms, oldest first.
  const std::vector<Term>& terms() {
    Compact();
    return terms_;
  }
  /// Keeps the terms from index `first` of terms() on (a restart at a road change).
  void KeepFrom(std::size_t first) {
    Compact();
    terms_.erase(terms_.begin(), terms_.begin() + static_cast<std::ptrdiff_t>(first));
    at_.erase(at_.begin(), at_.begin() + static_cast<std::ptrdiff_t>(first));
  }
  /// Index in terms() of the first term among the last `span` samples (size() when none).
  std::size_t FirstWithin(long long span) {
    Compact();
    std::size_t first = terms_.size();
    while (first > 0 && at_[first - 1] > count_ - 1 - span) --first;
    return first;
  }
  std::size_t size() const { return terms_.size() - head_; }
  bool empty() const { return size() == 0; }
  std::size_t skipped() const { return skipped_; }
  /// Samples since the last fit was due, and taken in all.
  long long since_fit() const { return since_fit_; }
  long long count() const { return count_; }

 private:
  void Compact() {
    if (head_ == 0) return;
    terms_.erase(terms_.begin(), terms_.begin() + static_cast<std::ptrdiff_t>(head_));
    at_.erase(at_.begin(), at_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }

  std::vector<Term> terms_;
  std::vector<long long> at_;  ///< the terms' sample indices
  std::size_t head_ = 0;       ///< terms before it have left the window
  long long count_ = 0, since_fit_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace mubench
