#pragma once
// Claims that respect their own evidence (docs/estimators.md, "Claims and
// their evidence"). Every estimator the registry creates, built in or from a
// plugin, answers through a ClaimGuard, which keeps three invariants:
//
//  1. A converged mu lies inside its own interval (a point without one is
//     the interval [mu, mu]).
//  2. A converged mu is never below the model-free bound of its evidence:
//     over the samples from the evidence span's first time to now, the
//     largest combined use |F| / Fz less what noise alone can add to a
//     maximum of that many samples,
//         B = max_i u_i - z(n) max_i sigma_i,
//     z(n) the 99 % quantile of the largest of n independent standard normal
//     draws (NoiseMaxQuantile) and sigma_i the noise of u_i: the source's
//     variances (TireSample::var_fy_n2, var_fz_n2; 0 for the truth) and what
//     the guard measures in the samples themselves (the spread of u's second
//     differences, for sources that give no variance and for the
//     part the source leaves out). A converged mu below B is contradicted
//     by its own data. The guard never moves a claim towards more grip than
//     the estimator said (B may come from a road the car has since left, at
//     the start of a window): where the interval reaches above B the point
//     is raised to B inside it and the interval stays; one wholly below B
//     becomes a `lower_bound` at its own lower end.
//  3. A converged claim's interval is at most kMaxConvergedWidth wide; a
//     wider one is an interval without a point: `lower_bound` with mu_lower
//     (at least B) and its mu_upper.
//
// A bound's upper end below B is dropped (the data shows more). Because the
// span runs to the current sample, a held claim whose upper end the tire
// now exceeds is withdrawn as well: summed over a car's four tires this is
// what keeps the car-level check (benchmarks/harness/car_bound.h).
#include <cstddef>
#include <deque>
#include <memory>
#include <vector>

#include "core/mu_estimator.h"

namespace mubench {

/// The 99 % quantile of the largest of n independent standard normal draws:
/// Phi^-1(0.99^(1/n)) (2.33 for one draw, 3.72 for 100, 4.42 for 2000).
double NoiseMaxQuantile(std::size_t n);

/// The model-free bound of a span of tire samples, the guard's one
/// definition (the property test recomputes it on its own, by brute force):
/// samples go in with Take, and Since(t) answers B over those from time t on
/// (the last kCapacity of them).
class EvidenceBound {
 public:
  static constexpr std::size_t kCapacity = 16384;
  EvidenceBound();
  void Reset();
  /// Takes a sample (a discontinuity drops what came before); samples that
  /// are no evidence (load <= 0, use beyond the friction range, time going
  /// back, not finite) are not taken. True when taken.
  bool Take(const TireSample& s);

  /// B over the samples taken at or after `from_s` (0 when there are none).
  double Since(double from_s);

 private:
  /// The largest use, the largest noise and the count of the samples from from_s on.
  struct Span {
    double max_use = 0.0, max_sigma = 0.0;
    std::size_t n = 0;
  };
  Span SpanSince(double from_s);
  /// The use and noise of one sample (NaN use: no evidence); `diff_sigma` the
  /// noise measured from the spread so far.
  static void UseOf(const TireSample& s, double diff_sigma, double* use, double* sigma);
  struct Item {
    double t, use, sigma;
    std::size_t index;
  };
  void Rebuild(double from_s);
  std::vector<Item> ring_;
  std::size_t taken_ = 0;                  ///< samples taken since Reset (the next one's index)
  std::deque<Item> max_use_, max_sigma_;  ///< decreasing maxima of the samples at or after from_
  double from_ = 0.0;
  bool has_from_ = false;
  std::size_t first_ = 0;  ///< index of the first sample at or after from_
  double last_t_ = 0.0, last_use_ = 0.0, prev_use_ = 0.0, diff_abs_ = 0.0;
  std::size_t diffs_ = 0;
  double diff_sigma_ = 0.0;
};

class ClaimGuard {
 public:
  void Reset() { bound_.Reset(); }
  /// Takes the sample and the estimator's answer to it; returns the answer
  /// with the invariants above kept (and MuEstimate::claim_check saying
  /// which one changed it).
  MuEstimate Apply(const TireSample& s, MuEstimate e);

 private:
  EvidenceBound bound_;
};

/// An estimator whose answers pass a ClaimGuard (what CreateEstimator returns).
class GuardedEstimator : public MuEstimator {
 public:
  explicit GuardedEstimator(std::unique_ptr<MuEstimator> inner) : inner_(std::move(inner)) {}
  void Reset() override {
    inner_->Reset();
    guard_.Reset();
  }
  MuEstimate Update(const TireSample& s) override { return guard_.Apply(s, inner_->Update(s)); }

 private:
  std::unique_ptr<MuEstimator> inner_;
  ClaimGuard guard_;
};

}  // namespace mubench
