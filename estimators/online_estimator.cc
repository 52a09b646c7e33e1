#include "estimators/online_estimator.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/stopwatch.h"

namespace mubench {

void OnlineOptions::Bind(OptionBinder& b) {
  excitation.Bind(b);
  b.Add("alpha_min_rad", &alpha_min_rad, "samples with |alpha| below this are skipped (rad)");
  b.Add("mu_init", &mu_init, "initial estimate");
  b.Add("mu_min", &mu_min, "lower bound of the estimate");
  b.Add("mu_max", &mu_max, "upper bound of the estimate");
  b.Add("min_updates", &min_updates, "mu-sensitive updates before an estimate is claimed");
  b.Add("regime_ratio", &regime_ratio, "a force below this share of the linear tire's marks the saturated regime");
  b.Add("fit_check", &fit_check, "at each excitation assessment, the memory's least-squares Dugoff minimum must not lie above the interval (else no point until the next)");
  b.Add("weighted", &weighted, "weight each update by 1 / the sample's effective variance where the force source gives one, relative to its running mean (no effect on the truth)");
  claim.Bind(b);
}

bool OnlineOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  if (!excitation.IsValid(error)) return false;
  if (!(mu_min > 0 && mu_min <= mu_init && mu_init <= mu_max)) {
    if (error) *error = fmt::format("expected 0 < mu_min <= mu_init <= mu_max, found {}, {}, {}", mu_min, mu_init, mu_max);
    return false;
  }
  if (!(alpha_min_rad >= 0 && alpha_min_rad < 0.5) || min_updates < 0 || !(regime_ratio > 0 && regime_ratio <= 1)) {
    if (error) *error = "expected alpha_min_rad in [0, 0.5), min_updates >= 0 and regime_ratio in (0, 1]";
    return false;
  }
  return true;
}

OnlineMuEstimator::OnlineMuEstimator(const OnlineOptions& o) : oo_(o), excitation_(o.excitation) {
  if (o.fit_check) {
    ExactOptions eo;
    eo.mu_min = o.mu_min;
    eo.mu_max = o.mu_max;
    check_solver_ = std::make_unique<ExactSolver>(eo);
  }
}

void OnlineMuEstimator::Reset() {
  memory_.Reset();
  excitation_.Reset();
  updates_ = usable_ = 0;
  last_usable_ = -1;
  index_ = 0;
  skipped_ = 0;
  mean_abs_error_ = 0;
  mean_inv_var_ = 0;
  weighted_ = 0;
  check_mu_ = NAN;
  ResetState();
}

MuEstimate OnlineMuEstimator::Update(const TireSample& s) { return memory_.Apply(s, Claim(s)); }

MuEstimate OnlineMuEstimator::Claim(const TireSample& s) {
  MuEstimate e;
  e.fresh = true;
  const long long i = index_++;
  if (IsUsable(s, oo_.alpha_min_rad)) {
    DugoffTerm t = DugoffWindow::TermOf(s);  // the window solvers' formulas
    if (oo_.weighted && t.var_f > 0) {
      // Relative to the running harmonic mean of the variances over the
      // memory, as a window's weights are (DugoffWindow::ApplyWeights).
      const double inv = 1.0 / t.var_f;
      ++weighted_;
      mean_inv_var_ += (inv - mean_inv_var_) / static_cast<double>(std::min<long long>(weighted_, oo_.excitation.online_memory));
      t.w = std::clamp(inv / mean_inv_var_, 1.0 / DugoffWindow::kMaxWeightRatio, DugoffWindow::kMaxWeightRatio);
    }
    excitation_.Add(t);
    double err = 0;
    if (Step(t, &err)) ++updates_;
    ++usable_;
    last_usable_ = i;
    const double g = 1.0 / std::min<double>(static_cast<double>(usable_), oo_.excitation.online_memory);
    mean_abs_error_ += g * (std::abs(err) - mean_abs_error_);
  } else {
    ++skipped_;
  }
  e.samples_used = static_cast<std::size_t>(usable_);
  e.samples_skipped = skipped_;
  if (last_usable_ < 0 || i - last_usable_ >= oo_.excitation.online_memory) {
    e.status = MuStatus::kNoData;
    return e;
  }
  const double m = mu();
  if (excitation_.Due() || !excitation_.has_verdict()) {
    SolveTimer timer;
    excitation_.Assess(m, stiffness_scale());
    if (check_solver_ && excitation_.verdict().determined) {
      check_window_.Clear();
      check_window_.Append(excitation_.terms(), excitation_.terms() + excitation_.size());
      const WindowFit f = check_solver_->Fit(check_window_);
      check_mu_ = f.ok ? f.mu : NAN;
    } else {
      check_mu_ = NAN;
    }
    e.solved = true;
    timer.Stop(&e.solve_ns, &e.solve_cpu_ns);
  }
  const ExcitationVerdict& v = excitation_.verdict();
  e.mu_lower = v.mu_lower;
  e.mean_force_error_n = mean_abs_error_;
  const bool enough = updates_ >= oo_.min_updates;
  const bool excited = !oo_.excitation.enabled || v.determined;
  if (!std::isfinite(m)) {
    e.status = MuStatus::kDiverged;
  } else if (!enough || !excited) {
    e.status = MuStatus::kLowerBound;
  } else if (m <= oo_.mu_min * (1 + 1e-9) || m >= oo_.mu_max * (1 - 1e-9)) {
    e.status = MuStatus::kDiverged;  // excited, yet held at an end of its range: the data pushed it out
  } else {
    e.status = MuStatus::kConverged;
    if (oo_.excitation.enabled && (v.Disagrees(m) || v.Disagrees(check_mu_))) {
      // The estimate, or the memory's least-squares fit, above the data's
      // interval: no point (ExcitationVerdict::Disagrees).
      e.status = MuStatus::kLowerBound;
      e.mu_upper = std::max(m, std::isfinite(check_mu_) ? check_mu_ : m);
    } else if (oo_.excitation.enabled) {
      e.mu = v.Clamp(m);
      e.mu_upper = v.mu_upper;
    } else {
      e.mu = m;
      e.mu_lower = std::min(v.mu_lower, m);
      e.mu_upper = std::isfinite(v.mu_upper) ? std::max(v.mu_upper, m) : m;
    }
  }
  return e;
}

}  // namespace mubench
