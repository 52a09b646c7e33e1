#pragma once
// The excitation test shared by every estimator: does the data determine mu,
// or only a lower bound? (DESIGN.md, "The physics every part must respect";
// the derivation is in docs/estimators.md.)
//
// A Dugoff fit always returns a number; on a weakly excited window of a real
// tire it is a confident wrong number (often half the true mu). So the test
// looks at the data, not at the solver, and at what every tire shares: below
// its limit a tire's force still grows with slip, at its limit it does not
// (the plateau). In normalised form, X = C|tan alpha| / Fz (the linear tire's
// force ratio) and Y = |Fy| / Fz:
//  0. force: the most demanding samples (largest X, the top `top_fraction`)
//     must carry a real lateral force, median Y >= min_force_ratio (on a
//     straight road they are noise), and the lateral force must dominate,
//     median |Fy| / |F| >= min_lateral_share (with braking or traction
//     dominating, the combined force no longer grows with the lateral slip
//     however far the tire is from its limit).
//  1. plateau: the local slope dY/dX over those samples (least squares, with
//     its standard error inflated for the samples' correlation), relative to
//     the tire's own initial slope k (median Y/X of the samples at 5-30 % of
//     the top force), must be small: slope + z se <= max_plateau_slope k;
//     and not impossibly negative: slope - z se >= min_plateau_slope k (no
//     tire's force falls with slip faster than it rose at small slip; such a
//     slope is the tire's relaxation lag as the slip reverses, a loop in the
//     data, not its curve).
//  2. errors in variables (option errors_in_variables, off by default): where
//     the source gives its slip angle's variance (the observers), the top
//     samples' spread in X must be mostly real: reliability 1 - var_x / var(X)
//     >= min_slip_reliability, and the slope and its error are divided by it
//     (the least-squares slope on an uncertain X is flattened by that ratio).
// When one fails, the estimate becomes `lower_bound`.
//
// Interval (nominal 90 %): below, the model-free bound mu >= |F| / Fz (|F| the
// combined force), at a high quantile after removing twice the fit's RMS force
// error, so that neither outliers nor noise lift it; above, the top force ratio
// divided by the smallest utilisation a tire can have at that slope ratio rho:
// 1 - bend sqrt(rho) (Dugoff's curve, the slowest of the families to reach its
// peak, gives bend = 0.5), and never above sliding_floor (a tire past its peak
// slides at no less than that share of it; where the slope is significantly
// negative, the tire is past its peak and may slide lower: past_peak_floor).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/options.h"
#include "core/quantile.h"
#include "estimators/dugoff_window.h"

namespace mubench {

struct ExcitationOptions {
  bool enabled = true;               ///< false: the seed's behaviour (only a zero Jacobian gives lower_bound)
  double min_force_ratio = 0.03;     ///< median |Fy| / Fz of the top samples needed (1)
  double min_lateral_share = 0.7;    ///< median |Fy| / |F| of the top samples needed: the lateral force dominates (1)
  double top_fraction = 0.1;         ///< share of samples, by slip demand C|tan a|/Fz, the plateau test looks at
  int min_top_samples = 20;          ///< at least this many samples in that share
  double max_plateau_slope = 0.2;    ///< largest local slope, relative to the initial one, that counts as the plateau (1)
  double min_plateau_slope = -1.0;   ///< the slope ratio's lower confidence bound must be at least this (1)
  double confidence_z = 1.645;       ///< one-sided normal quantile of the slope's upper confidence bound
  double correlation_samples = 10;   ///< consecutive samples per independent residual (inflates the slope's standard error)
  double bend = 0.5;                 ///< upper end: utilisation >= 1 - bend sqrt(rho) at slope ratio rho
  double sliding_floor = 0.9;        ///< upper end: utilisation assumed at most this at the plateau (sliding / peak force)
  double past_peak_floor = 0.7;      ///< upper end where the slope is significantly negative (past the peak, sliding)
  bool errors_in_variables = false;  ///< correct the slope for the source's slip variance and require min_slip_reliability (2)
  double min_slip_reliability = 0.5; ///< with errors_in_variables: share of the top samples' spread in x beyond the source's slip uncertainty (1)
  double bound_quantile = 0.98;      ///< quantile of |F| / Fz taken as the lower bound
  int online_memory = 2000;          ///< online estimators: usable samples the test looks back over
  int online_assess_every = 426;     ///< online estimators: samples between two runs of the test (1 s at 426 Hz)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

struct ExcitationVerdict {
  bool determined = false;
  double mu_lower = 0.0;          ///< the model-free bound
  double mu_upper = NAN;          ///< upper end of the interval (finite when the window reached the plateau region)
  double force_ratio = 0.0;       ///< median |Fy| / Fz of the top samples
  double plateau_slope = NAN;     ///< local slope of the top samples / initial slope
  double plateau_slope_upper = NAN;  ///< its upper confidence bound
  double stiffness_seen = 1.0;    ///< the initial slope k (the window's own small-slip stiffness scale)
  double plateau_slope_lower = NAN;  ///< the slope ratio's lower confidence bound
  double lateral_share = 0.0;     ///< median |Fy| / |F| of the top samples
  double slip_reliability = 1.0;  ///< 1 - (the source's variance of x) / (the top samples' variance of x): errors in variables

  /// The interval's clamp of a point estimate (determined verdicts only).
  double Clamp(double mu) const;
  /// True when a fit's mu lies above the interval's upper end: the fit sees a
  /// tire below its limit where the data's shape says it is at its plateau.
  /// The two disagree, so no point is claimed: the estimators report
  /// `lower_bound` with mu_upper = max(upper end, fit) (docs/estimators.md,
  /// "The source's uncertainty").
  bool Disagrees(double mu) const;
  static constexpr double kDisagreeTolerance = 1e-6;
};

/// The least reliability ratio the slope is corrected by (a smaller one
/// leaves the slope undetermined: the test fails on min_slip_reliability).
inline constexpr double kMinDilution = 0.05;

/// Bounds of the initial slope k (relative to the nominal stiffness).
inline constexpr double kMinInitialSlope = 0.5, kMaxInitialSlope = 1.1;

/// Assesses a window. `fit_cost` is the fit's cost (its RMS force error is the
/// noise the lower bound discounts); `k_hat` the fit's stiffness scale, used
/// when the window has too few small-slip samples to see its own.
ExcitationVerdict AssessWindow(const DugoffWindow& w, double k_hat, double fit_cost, const ExcitationOptions& o);

/// The model-free bound over a window: quantile q of (|F| - 2 noise_n) / Fz,
/// where noise_n is the RMS force error of the fit (so noise on small forces,
/// as on ice, does not lift the bound above the truth).
double WindowLowerBound(const DugoffWindow& w, double q, double noise_n = 0.0);

/// The noise the bound discounts: the RMS force error of a fit with cost
/// `fit_cost` over n samples (0 when there is none or it is not finite).
double FitNoise(double fit_cost, std::size_t n);

/// Buffers the test reuses: an estimator keeps one, so that once they have
/// grown a test allocates nothing.
struct ExcitationWorkspace {
  std::vector<std::pair<double, std::uint32_t>> by_x;
  std::vector<double> ys, lateral, share, low;
  StreamQuantile quantile;
};

/// The two above over the terms [terms, terms + n) (time order), with the
/// workspace's buffers. AssessTerms takes the bound already computed
/// (LowerBoundOf with noise FitNoise(fit_cost, n)), so that a caller that
/// needs the bound anyway computes it once; the verdict is AssessWindow's.
double LowerBoundOf(const DugoffTerm* terms, std::size_t n, double q, double noise_n, ExcitationWorkspace& ws);
ExcitationVerdict AssessTerms(const DugoffTerm* terms, std::size_t n, double k_hat, double mu_lower, const ExcitationOptions& o,
                              ExcitationWorkspace& ws);

/// The same test for online estimators: the last `online_memory` usable
/// samples are kept, and every `online_assess_every` samples the test runs
/// over them with the current estimate; the verdict holds until the next run.
/// The terms stay where Add wrote them: a mirrored ring (each term written
/// twice, `online_memory` apart) holds the last `online_memory` of them
/// contiguous and in time order, so an assessment copies nothing. The
/// assessment itself is recomputed, not kept incrementally: its order
/// statistics (the top slip demands, the bound's quantile at the current
/// noise) are cheaper by selection once per assessment than a sorted
/// structure updated at every sample.
class OnlineExcitation {
 public:
  explicit OnlineExcitation(const ExcitationOptions& o);
  void Reset();
  void Add(const DugoffTerm& t) {
    ring_[next_] = t;
    ring_[next_ + memory_] = t;
    if (++next_ == memory_) next_ = 0;
    if (size_ < memory_) ++size_;
    ++since_;
  }
  /// True when enough samples arrived since the last assessment.
  bool Due() const { return since_ >= o_.online_assess_every; }
  /// Runs the test (or, when the options disable it, only the lower bound).
  void Assess(double mu_hat, double k_hat = 1.0);
  bool has_verdict() const { return has_verdict_; }
  const ExcitationVerdict& verdict() const { return verdict_; }
  /// The terms in memory, oldest first, contiguous: [terms(), terms() + size()).
  const DugoffTerm* terms() const { return ring_.data() + next_ + memory_ - size_; }
  std::size_t size() const { return size_; }

 private:
  ExcitationOptions o_;
  std::size_t memory_;
  std::vector<DugoffTerm> ring_;  ///< 2 x memory_: term i at i % memory_ and at that + memory_
  std::size_t next_ = 0, size_ = 0;
  int since_ = 0;
  ExcitationWorkspace ws_;
  bool has_verdict_ = false;
  ExcitationVerdict verdict_;
};

}  // namespace mubench
