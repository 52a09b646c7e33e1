#pragma once
// Common frame of the online (per-sample) estimators: sample screening, the
// shared excitation test over a sliding memory, and the status of each
// estimate. A subclass implements one step of its update law.
//   - no usable sample within the memory           -> no_data
//   - fewer than min_updates mu-sensitive updates  -> lower_bound
//   - excitation test enabled and not passed        -> lower_bound
//   - the estimate at mu_min or mu_max               -> diverged
//   - otherwise                                     -> converged, clamped to
//     the excitation test's interval, which it reports
#include "core/mu_estimator.h"
#include "estimators/dugoff_window.h"
#include "estimators/excitation.h"
#include "estimators/claim_memory.h"
#include "estimators/exact.h"

namespace mubench {

struct OnlineOptions {
  ExcitationOptions excitation;
  double alpha_min_rad = 1e-3;  ///< |alpha| below this is skipped (rad)
  double mu_init = 0.5;         ///< initial estimate (1)
  double mu_min = 0.01;         ///< lower bound of the estimate (1)
  double mu_max = 2.0;          ///< upper bound of the estimate (1)
  int min_updates = 50;         ///< mu-sensitive updates before an estimate is claimed
  /// A sample whose force is below regime_ratio x the linear tire's is taken
  /// to be in Dugoff's saturated regime (lambda < 1, so mu < its breakpoint).
  double regime_ratio = 0.9;
  /// Weight each update by the inverse of the sample's effective variance
  /// where the source gives one, relative to their running harmonic mean over
  /// the memory (DugoffTerm::var_f; clamped to [0.1, 10]); 1 for the truth.
  bool weighted = true;
  /// At each excitation assessment, also find the memory's least-squares
  /// minimum of the Dugoff cost (exact's, estimators/exact.h); where it lies
  /// above the test's interval (ExcitationVerdict::Disagrees) no point is
  /// claimed until the next assessment, as for the window solvers.
  bool fit_check = true;

  /// Claims do not outlive their evidence (estimators/claim_memory.h).
  ClaimMemoryOptions claim;
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class OnlineMuEstimator : public MuEstimator {
 public:
  explicit OnlineMuEstimator(const OnlineOptions& o);
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;

 protected:
  /// One update with a usable sample; returns true when the sample moved mu
  /// (it was in the mu-sensitive region). `error_n` receives the force error.
  virtual bool Step(const DugoffTerm& t, double* error_n) = 0;
  virtual void ResetState() = 0;
  virtual double mu() const = 0;
  virtual double stiffness_scale() const { return 1.0; }

  OnlineOptions oo_;

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  OnlineExcitation excitation_;
  long long updates_ = 0;
  long long usable_ = 0;
  long long last_usable_ = -1, index_ = 0;
  std::size_t skipped_ = 0;
  double mean_abs_error_ = 0;
  double mean_inv_var_ = 0;  ///< running mean of 1 / var_f (weighted updates)
  long long weighted_ = 0;   ///< samples in it
  DugoffWindow check_window_;  ///< the memory's terms for the fit check
  std::unique_ptr<ExactSolver> check_solver_;
  double check_mu_ = NAN;      ///< the memory's least-squares mu at the last assessment
  ClaimMemory memory_{oo_.claim};
};

}  // namespace mubench
