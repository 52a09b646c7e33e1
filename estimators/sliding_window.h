#pragma once
// The one adapter from a window solver to a MuEstimator: keeps the last
// `window` samples and fits every `step` samples (the seed: 2000 and 2000 at
// 426 Hz, 4.7 s). Unusable samples count in the window but are not fed to the
// solver. After a fit:
//   - fewer than min_samples usable samples  -> no_data
//   - the solver failed                      -> diverged
//   - mu above every breakpoint (no sample depends on mu, zero Jacobian), or
//     a fit no better than the linear tire's, or the excitation test fails
//                                            -> lower_bound
//   - otherwise                              -> converged
// Before the first window is full, the samples so far give a `lower_bound`
// (every 213 samples, 0.5 s at 426 Hz; with the RMS step-to-step force change
// as the noise to discount). Between fits the last estimate is repeated with
// fresh = false. A sample
// marked `discontinuity` (its observer re-initialised) empties the window and
// withdraws the last estimate: the window restarts with that sample.
#include <memory>
#include <vector>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/window_solver.h"

namespace mubench {

struct SlidingWindowOptions {
  int window = 2000;           ///< samples per window
  int step = 2000;             ///< samples between fits
  double alpha_min_rad = 1e-3; ///< |alpha| below this is skipped (the seed's singularity test)
  int min_samples = 20;        ///< usable samples a window needs for a fit

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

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

 private:
  MuEstimate FitWindow();
  /// window_ = the usable terms of the last `samples` samples, oldest first.
  void BuildWindow();
  void ClearWindow();

  std::unique_ptr<WindowSolver> solver_;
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
  MuEstimate last_;
  WindowFit last_fit_;
  ExcitationVerdict last_verdict_;
};

}  // namespace mubench
