#pragma once
// The one adapter from a window solver to a MuEstimator: keeps the last
// `window` samples and fits every `step` samples (the seed: 2000 and 2000 at
// 426 Hz, 4.7 s). Unusable samples count in the window but are not fed to the
// solver. After a fit:
//   - fewer than min_samples usable samples  -> no_data
//   - the solver failed                      -> diverged
//   - the solver marked the fit bound_only (its own test: brush_lm), or
//     mu above every breakpoint (no sample depends on mu, zero Jacobian), or
//     a fit no better than the linear tire's, or the excitation test fails
//                                            -> lower_bound
//   - otherwise                              -> converged
// Before the first window is full, the samples so far give a `lower_bound`
// (every 213 samples, 0.5 s at 426 Hz; with the RMS step-to-step force change
// as the noise to discount). Between fits the last estimate is repeated with
// fresh = false. A sample
// marked `discontinuity` (its observer re-initialised) empties the window and
// withdraws the last estimate: the window restarts with that sample.
//
// Road-change detection (option change_detection, docs/estimators.md): after
// each fit, every new usable sample's force error against a reference tire,
// in units of the fit's RMS error widened by a model-error share of the
// predicted force and a floor, feeds one-sided CUSUM tests (Page 1954). After
// a converged fit the reference is the fitted tire (mu and stiffness scale;
// the solver's model, WindowSolver::ModelForce: Dugoff unless it fits another)
// and both tests run: a force above it or below it is a change. After a
// bound, the reference is the solver's tire at the bound (the least grip the
// data allow) and only the test for a force below it runs: more excitation
// on the same road gives more force than that tire, a lower-grip road less.
// When a test passes its threshold, the road changed: the samples before the
// change (where that test's sum last left zero) are dropped, the estimate is
// withdrawn and the window refit at once on the samples since; while the
// window refills it is refit every kWarmUpBoundEvery samples, then on the
// usual schedule. The estimate of the refit (at detection, or the first one
// with min_samples samples) carries road_change = true when it confirms
// another road (ConfirmsChange).
#include <memory>
#include <optional>
#include <vector>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/window_solver.h"
#include "estimators/claim_memory.h"

namespace mubench {

struct SlidingWindowOptions {
  int window = 2000;           ///< samples per window
  int step = 2000;             ///< samples between fits
  double alpha_min_rad = 1e-3; ///< |alpha| below this is skipped (the seed's singularity test)
  int min_samples = 20;        ///< usable samples a window needs for a fit
  bool change_detection = true;   ///< CUSUM road-change test on the fit's force errors (false: the seed's fixed windows)
  double change_drift = 1.5;      ///< CUSUM drift: normalised error that a sample must exceed to count (1)
  double change_threshold = 25.0; ///< CUSUM threshold: summed normalised excess that signals a change (1)
  double change_model_error = 0.15;  ///< share of the predicted force added to the fit's RMS error as model error (1)
  double change_floor = 0.02;     ///< least force error scale, as a share of Fz (1): a fit to noise-free forces is not exact on a new sample
  /// Weight each sample by the inverse of its effective variance where the
  /// source gives one (errors in variables, DugoffWindow::ApplyWeights).
  /// Off for lm (the seed's cost is the object of study) and for the
  /// solvers that check it on the same cost (ceres_lm, nlopt, exact).
  bool weighted = true;

  /// Claims do not outlive their evidence (estimators/claim_memory.h).
  ClaimMemoryOptions claim;
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// The window options of the solvers on the seed's unweighted cost (lm, and
/// ceres_lm, nlopt and exact, which check it): `weighted` off by default.
inline SlidingWindowOptions SeedCostWindow() {
  SlidingWindowOptions o;
  o.weighted = false;
  return o;
}

/// A detection after a bound b is confirmed by a new bound below this share of b.
inline constexpr double kConfirmShare = 0.8;

/// Before the first window is full, a bound is reported every this many samples.
inline constexpr long long kWarmUpBoundEvery = 213;

/// The noise a warm-up bound discounts when no fit tells it: the RMS
/// step-to-step change of the combined force over sqrt 2 (samples in time order).
double WarmUpNoise(const DugoffWindow& w);

class SlidingWindowEstimator : public MuEstimator {
 public:
  SlidingWindowEstimator(std::unique_ptr<WindowSolver> solver, const SlidingWindowOptions& window,
                         const ExcitationOptions& excitation);
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;

  /// The fit behind the last estimate (for tests and diagnostics).
  const WindowFit& last_fit() const { return last_fit_; }
  const ExcitationVerdict& last_verdict() const { return last_verdict_; }

  /// Whether the refit after a detection shows another road than the estimate
  /// before it: a converged estimate's class left, or a bound's grip clearly
  /// undercut (docs/estimators.md). An unconfirmed detection only refits.
  static bool ConfirmsChange(const MuEstimate& before, const MuEstimate& after);

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  MuEstimate FitWindow();
  /// window_ = the usable terms of the last `samples` samples, oldest first.
  void BuildWindow();
  void ClearWindow();
  /// Sets the change test's reference to the last fit (when it is usable).
  void SetReference();
  /// Feeds the change test one usable term; true when it signals a change,
  /// with *first the count_ index of the first sample of the new road.
  bool ChangeTest(const DugoffTerm& t, long long* first);
  /// Keeps only the samples from count_ index `first` on: the window restarts with them.
  void RestartFrom(long long first);
  /// What a refilling window shows when it is too short for a fit: a bound.
  MuEstimate PartialBound();

  std::unique_ptr<WindowSolver> solver_;
  bool dugoff_ = true;  ///< solver_->FitsDugoff(): the change test calls DugoffWindow::Model directly
  SlidingWindowOptions wo_;
  ExcitationOptions eo_;
  // Each usable sample's term is made once, when it arrives (TermOf: a tan,
  // divisions), into a ring of the usable terms; usable_ flags the samples,
  // so that in_window_ counts the usable ones among the last `window`.
  std::vector<DugoffTerm> terms_;  ///< ring of the last `window` usable terms
  long long term_count_ = 0;       ///< usable terms since the window restarted
  std::size_t in_window_ = 0;      ///< usable samples among the last min(count_, window)
  std::vector<char> usable_;
  long long count_ = 0;
  std::size_t skipped_ = 0;
  DugoffWindow window_;
  ExcitationWorkspace ws_;
  // The change test: the reference tire (from the last fit) and the sums.
  bool ref_ok_ = false;
  bool ref_two_sided_ = false;  ///< converged reference: a force above it is a change too
  double ref_mu_ = 0, ref_k_ = 1, ref_sigma_ = 0;
  double g_up_ = 0, g_down_ = 0;         ///< CUSUM sums: force above / below the reference tire's
  long long up_start_ = 0, down_start_ = 0;  ///< count_ index where each sum last left zero
  bool refilling_ = false;  ///< the window restarted at a detected change and is not full yet
  bool refit_due_ = false;  ///< a refit is owed as soon as the refilling window has min_samples
  std::optional<MuEstimate> pending_;  ///< the estimate before a detection the next refit is to confirm
  MuEstimate last_;
  WindowFit last_fit_;
  ExcitationVerdict last_verdict_;
  ClaimMemory memory_{wo_.claim};
};

}  // namespace mubench
