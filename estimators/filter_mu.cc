#include "estimators/filter_mu.h"

#include "core/grip_margin.h"

#include <cmath>

#include "core/stopwatch.h"
#include "estimators/observers/ekf.h"
#include "estimators/observers/filter_model.h"
#include "estimators/observers/ukf.h"

namespace mubench {

void FilterMuOptions::Bind(OptionBinder& b) {
  kalman.Bind(b);
  excitation.Bind(b);
  b.Add("max_mu_std", &max_mu_std, "largest mu standard deviation claimed as an estimate");
  b.Add("alpha_min_rad", &alpha_min_rad, "tire samples below this slip angle do not enter the excitation test (rad)");
  claim.Bind(b);
}

bool FilterMuOptions::IsValid(std::string* error) const {
  if (!kalman.IsValid(error) || !excitation.IsValid(error) || !claim.IsValid(error)) return false;
  if (!(max_mu_std > 0) || !(alpha_min_rad >= 0)) {
    if (error) *error = "max_mu_std must be positive and alpha_min_rad non-negative";
    return false;
  }
  return true;
}

FilterMuEstimator::FilterMuEstimator(const FilterMuOptions& o, bool unscented) : o_(o) {
  if (unscented) filter_ = std::make_unique<UkfObserver>(o.kalman);
  else filter_ = std::make_unique<EkfObserver>(o.kalman);
  for (auto& e : excitation_) e = std::make_unique<OnlineExcitation>(o.excitation);
}

void FilterMuEstimator::Reset(const VehicleParams& vehicle) {
  v_ = vehicle;
  filter_->Reset(vehicle);
  for (auto& e : excitation_) e->Reset();
  for (auto& m : memory_) m.Reset();
  for (auto& g : guard_) g.Reset();
  skipped_ = 0;
}

std::array<MuEstimate, kNumWheels> FilterMuEstimator::Update(const SensorSample& s) {
  const TireStates forces = filter_->Update(s);
  if (forces.reinitialised)
    for (auto& e : excitation_) e->Reset();
  std::array<MuEstimate, kNumWheels> out;
  for (int w = 0; w < kNumWheels; ++w) {
    MuEstimate& e = out[w];
    e.fresh = true;
    const int idx = IsFront(w) ? fx::kMuf : fx::kMur;
    const double mu = filter_->state()(idx);
    const double sd = std::sqrt(std::max(filter_->covariance()(idx, idx), 0.0));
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
    if (ex.Due() || !ex.has_verdict()) {
      SolveTimer timer;
      ex.Assess(mu);
      e.solved = true;
      timer.Stop(&e.solve_ns, &e.solve_cpu_ns);
    }
    e.mu_lower = ex.verdict().mu_lower;
    if (!forces.ok) {
      e.status = MuStatus::kDiverged;
      continue;
    }
    const ExcitationVerdict& v = ex.verdict();
    const bool excited = !o_.excitation.enabled || v.determined;
    if (excited && std::isfinite(mu) && (mu <= FilterModel::kMinMu * (1 + 1e-9) || mu >= FilterModel::kMaxMu * (1 - 1e-9))) {
      e.status = MuStatus::kDiverged;  // the state sits at an end of its range: the number is the range's
    } else if (excited && o_.excitation.enabled && sd <= o_.max_mu_std && v.Disagrees(mu)) {
      e.status = MuStatus::kLowerBound;  // the state above the data's interval: no point (ExcitationVerdict::Disagrees)
      e.mu_upper = mu;
    } else if (excited && sd <= o_.max_mu_std && std::isfinite(mu)) {
      e.status = MuStatus::kConverged;
      // The friction state clamped into the excitation test's interval, which
      // is reported; without one (test off), the state's own 90 % band, widened
      // to hold the test's bounds.
      const double lo = mu - 1.645 * sd, hi = mu + 1.645 * sd;
      if (o_.excitation.enabled) {
        e.mu = v.Clamp(mu);
        e.mu_upper = std::isfinite(v.mu_upper) ? v.mu_upper : hi;
      } else {
        e.mu = mu;
        e.mu_lower = std::max(0.0, std::min(v.mu_lower, lo));
        e.mu_upper = std::max(std::isfinite(v.mu_upper) ? v.mu_upper : hi, mu);
      }
    } else {
      e.status = MuStatus::kLowerBound;
    }
    e.mean_force_error_n = 0.5 * filter_->tire_residual_n(IsFront(w));
  }
  // Claims do not outlive their evidence: each wheel's answer through its
  // memory, on the lateral force the excitation test's bound is made of.
  for (int w = 0; w < kNumWheels; ++w) {
    const TireState& t = forces.tires[w];
    TireSample ts{s.t, t.fy_n, t.fz_n, t.alpha_rad, v_.cornering_stiffness_n_per_rad(w)};
    ts.speed_mps = s.vx;
    ts.discontinuity = forces.reinitialised;
    ts.fx_n = AxSplitFx(v_.mass_kg, s.ax, w, GripOptions{});  // the guard's combined use (core/grip_margin.h)
    if (!std::isfinite(ts.fx_n)) ts.fx_n = 0.0;
    ts.var_fy_n2 = t.var_fy;
    ts.var_fz_n2 = t.var_fz;
    ts.var_alpha_rad2 = t.var_alpha;
    // The claim guard on the filter's own tire samples, as for the tire-level
    // estimators (estimators/claim_guard.h).
    out[w] = guard_[w].Apply(ts, memory_[w].Apply(ts, out[w]));
  }
  return out;
}

}  // namespace mubench
