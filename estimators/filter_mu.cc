#include "estimators/filter_mu.h"

#include <cmath>

#include "estimators/ekf.h"
#include "estimators/ukf.h"

namespace mubench {

void FilterMuOptions::Bind(OptionBinder& b) {
  kalman.Bind(b);
  excitation.Bind(b);
  b.Add("max_mu_std", &max_mu_std, "largest mu standard deviation claimed as an estimate");
  b.Add("alpha_min_rad", &alpha_min_rad, "tire samples below this slip angle do not enter the excitation test (rad)");
}

bool FilterMuOptions::IsValid(std::string* error) const {
  if (!kalman.IsValid(error) || !excitation.IsValid(error)) return false;
  if (!(max_mu_std > 0) || !(alpha_min_rad >= 0)) {
    if (error) *error = "max_mu_std must be positive and alpha_min_rad non-negative";
    return false;
  }
  return true;
}

FilterMuEstimator::FilterMuEstimator(const FilterMuOptions& o, bool unscented) : o_(o) {
  if (unscented) {
    mu_filter_ = std::make_unique<UkfObserver>(o.kalman, true);
    force_filter_ = std::make_unique<UkfObserver>(o.kalman, false);
  } else {
    mu_filter_ = std::make_unique<EkfObserver>(o.kalman, true);
    force_filter_ = std::make_unique<EkfObserver>(o.kalman, false);
  }
  for (auto& e : excitation_) e = std::make_unique<OnlineExcitation>(o.excitation);
}

void FilterMuEstimator::Reset(const VehicleParams& vehicle) {
  v_ = vehicle;
  mu_filter_->Reset(vehicle);
  force_filter_->Reset(vehicle);
  for (auto& e : excitation_) e->Reset();
  skipped_ = 0;
}

std::array<MuEstimate, kNumWheels> FilterMuEstimator::Update(const SensorSample& s) {
  const TireStates joint = mu_filter_->Update(s);
  const TireStates forces = force_filter_->Update(s);
  std::array<MuEstimate, kNumWheels> out;
  for (int w = 0; w < kNumWheels; ++w) {
    MuEstimate& e = out[w];
    e.fresh = true;
    const int idx = IsFront(w) ? fx::kP1 : fx::kP2;
    const double mu = mu_filter_->state()(idx);
    const double sd = std::sqrt(std::max(mu_filter_->covariance()(idx, idx), 0.0));
    const TireState& t = forces.tires[w];
    const TireSample ts{s.t, t.fy_n, t.fz_n, t.alpha_rad, v_.cornering_stiffness_n_per_rad(w)};
    OnlineExcitation& ex = *excitation_[w];
    if (IsUsable(ts, o_.alpha_min_rad)) {
      ex.Add(DugoffWindow::TermOf(ts));
      ++e.samples_used;
    } else {
      ++skipped_;
    }
    e.samples_skipped = skipped_;
    if (ex.Due() || !ex.has_verdict()) ex.Assess(mu);
    e.mu_lower = ex.verdict().mu_lower;
    if (!joint.ok) {
      e.status = MuStatus::kDiverged;
      continue;
    }
    const bool excited = !o_.excitation.enabled || ex.verdict().determined;
    if (excited && sd <= o_.max_mu_std && std::isfinite(mu)) {
      e.status = MuStatus::kConverged;
      e.mu = mu;
    } else {
      e.status = MuStatus::kLowerBound;
    }
    e.mean_force_error_n = std::abs(joint.tires[w].fy_n - t.fy_n);
  }
  return out;
}

}  // namespace mubench
