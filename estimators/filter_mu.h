#pragma once
// `ekf_mu`, `ukf_mu`: the joint approach of the literature, where mu is a state
// of the vehicle filter, against the seed's two-stage approach (observer, then
// a mu estimator). These estimators read the sensors, not tire samples. The
// filter is the `ekf`/`ukf` observer itself: its nominal brush tire carries a
// friction state per axle (estimators/observers/filter_model.h), which is the
// estimate of both wheels of that axle.
// Honesty: the filter's own mu variance says little on a real tire (its nominal
// tire can fit a wrong mu confidently, DESIGN.md), so each wheel's estimate
// also passes the shared excitation test, fed with the filter's own tire
// samples and evaluated at the filter's mu. A wheel is `converged` when that
// test passes and the mu standard deviation is at most max_mu_std; otherwise
// `lower_bound`. A re-initialisation of the filter clears the test's memory.
#include <array>
#include <memory>

#include "core/mu_estimator.h"
#include "core/observer.h"
#include "estimators/excitation.h"
#include "estimators/claim_guard.h"
#include "estimators/claim_memory.h"
#include "estimators/observers/filter_observer.h"

namespace mubench {

struct FilterMuOptions {
  KalmanOptions kalman;
  ExcitationOptions excitation;
  double max_mu_std = 0.1;      ///< largest mu standard deviation claimed as an estimate (1)
  double alpha_min_rad = 1e-3;  ///< tire samples below this slip angle do not enter the test (rad)
  /// Claims do not outlive their evidence (estimators/claim_memory.h), per wheel.
  ClaimMemoryOptions claim;

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class FilterMuEstimator {
 public:
  FilterMuEstimator(const FilterMuOptions& o, bool unscented);
  void Reset(const VehicleParams& vehicle);
  std::array<MuEstimate, kNumWheels> Update(const SensorSample& s);

 private:
  FilterMuOptions o_;
  std::unique_ptr<FilterObserver> filter_;
  std::array<std::unique_ptr<OnlineExcitation>, kNumWheels> excitation_;
  VehicleParams v_;
  std::size_t skipped_ = 0;
  std::array<ClaimGuard, kNumWheels> guard_;
  std::array<ClaimMemory, kNumWheels> memory_{ClaimMemory(o_.claim), ClaimMemory(o_.claim), ClaimMemory(o_.claim), ClaimMemory(o_.claim)};
};

}  // namespace mubench
