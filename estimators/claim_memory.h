#pragma once
// Claims must not outlive the road they came from (docs/estimators.md,
// "Claim memory"). An estimator's claim (an estimate, its interval, or a
// bound) rests on evidence: samples that show it. For a bound, a sample whose
// friction in use |F| / Fz is at or near it (at least `bound_share` of it);
// for an estimate, a sample that excites the tire to at least
// `estimate_share` of the claimed mu (below that share a tire's force says
// little about its peak: half the grip for Dugoff's curve, less for the
// estimators that read the curve's shape). A claim whose last evidence lies
// more than `memory_m` of driving behind is replaced by what the samples since
// then show alone: their own bound (never above the claim's lower end), or
// nothing. A sample whose |F| / Fz lies beyond the friction range (a lifted
// wheel's tiny load) is no evidence. What the rule cannot see: a new road
// that still shows the share of the old claim (a dry estimate of 1.0 driven
// at 0.55 on a wet road of 0.6) keeps it; that is the change tests' work. Distance is the speed over ground (TireSample::speed_mps) times
// the time between samples; without a speed, `fallback_speed_mps`.
//
// The one helper of every window estimator (sliding_window, sample_window's
// trail and slip_slope, exact_incremental), the online estimators (rls,
// gradient_descent), imm and the filters' friction states (ekf_mu, ukf_mu).
#include <cstddef>
#include <deque>
#include <string>

#include "core/mu_estimator.h"
#include "core/options.h"

namespace mubench {

struct ClaimMemoryOptions {
  /// Distance a claim may outlive its last evidence (m). The default is the
  /// length of a short ice patch: the `roads` suite's shortest patch is 20 m
  /// and a car passes 50 m in 3 s at 60 km/h; docs/estimators.md says why.
  double memory_m = 50.0;
  /// A sample at this share of a claimed estimate's mu is evidence for it (1).
  double estimate_share = 0.5;
  /// A sample at this share of a claimed bound is evidence for it (1).
  double bound_share = 0.9;
  /// Speed assumed where a sample carries none (m/s).
  double fallback_speed_mps = 15.0;

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class ClaimMemory {
 public:
  explicit ClaimMemory(ClaimMemoryOptions o = {}) : o_(o) {}
  void Reset();
  /// Takes the sample and the estimator's answer to it; returns the answer
  /// (with the memory's span as its evidence span where it gives none),
  /// or, where its claim has no evidence within the memory, what the
  /// samples of the memory show alone (a `lower_bound` of their largest
  /// |F| / Fz, capped at the claim's lower end; `no_data` without one; road_p,
/// where given, equal over the classes that reach above that bound).
  MuEstimate Apply(const TireSample& s, MuEstimate e);
  /// The largest |F| / Fz of the usable samples within the memory (0: none).
  double RecentUse() const { return window_.empty() ? 0.0 : window_.front().use; }
  /// Time of the oldest sample within the memory (NaN: none): the evidence
  /// span an estimator without a span of its own reports, [this, now].
  double SpanStart() const { return stamps_.empty() ? NAN : stamps_.front().t; }
  /// Distance driven since Reset or the last discontinuity (m).
  double Odometer() const { return odometer_; }
  const ClaimMemoryOptions& options() const { return o_; }

 private:
  struct Entry {
    double at_m, use;
  };
  struct Stamp {
    double at_m, t;
  };
  ClaimMemoryOptions o_;
  double odometer_ = 0.0, last_t_ = 0.0;
  bool started_ = false;
  std::deque<Entry> window_;  ///< decreasing use: the front is the largest within the memory
  std::deque<Stamp> stamps_;  ///< every sample's time within the memory: the front is the memory's span start
};

}  // namespace mubench
