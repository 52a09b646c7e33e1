#include "estimators/sliding_window.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stopwatch.h"

namespace mubench {

namespace {
double Sq(double x) { return x * x; }
}  // namespace

void SolverBounds::Bind(OptionBinder& b) {
  b.Add("mu_init", &mu_init, "initial mu of the iteration (the seed uses 0.01)");
  b.Add("mu_min", &mu_min, "lower bound of mu");
  b.Add("mu_max", &mu_max, "upper bound of mu");
}

bool SolverBounds::IsValid(std::string* error) const {
  if (!(mu_min > 0 && mu_min < mu_max && mu_init >= mu_min && mu_init <= mu_max)) {
    if (error) *error = fmt::format("expected 0 < mu_min <= mu_init <= mu_max, found {}, {}, {}", mu_min, mu_init, mu_max);
    return false;
  }
  return true;
}

void SlidingWindowOptions::Bind(OptionBinder& b) {
  b.Add("window", &window, "samples per window (the seed: 2000 = 4.7 s at 426 Hz)");
  b.Add("step", &step, "samples between fits (the seed: 2000)");
  b.Add("alpha_min_rad", &alpha_min_rad, "samples with |alpha| below this are skipped (rad)");
  b.Add("min_samples", &min_samples, "usable samples a window needs for a fit");
  b.Add("change_detection", &change_detection, "CUSUM road-change test on the fit's force errors: drop the samples before a change and refit at once");
  b.Add("change_drift", &change_drift, "CUSUM drift: normalised force error a sample must exceed to count");
  b.Add("change_threshold", &change_threshold, "CUSUM threshold: summed normalised excess that signals a road change");
  b.Add("change_model_error", &change_model_error, "share of the predicted force added to the fit's RMS error as model error");
  b.Add("change_floor", &change_floor, "least force error scale of the change test, as a share of Fz");
  b.Add("weighted", &weighted, "weight each sample by 1 / its effective variance where the force source gives one (an observer's var_fy, var_alpha, var_fz); no effect on the truth");
  claim.Bind(b);
}

bool SlidingWindowOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (window < 1 || window > 1000000) return fail(fmt::format("window must be 1 to 1000000 samples, found {}", window));
  if (step < 1) return fail(fmt::format("step must be at least 1, found {}", step));
  if (!(alpha_min_rad >= 0 && alpha_min_rad < 0.5)) return fail(fmt::format("alpha_min_rad must be in [0, 0.5), found {}", alpha_min_rad));
  if (min_samples < 1) return fail("min_samples must be at least 1");
  if (!(change_drift >= 0 && change_drift <= 100)) return fail(fmt::format("change_drift must be in [0, 100], found {}", change_drift));
  if (!(change_threshold > 0 && change_threshold <= 1e6))
    return fail(fmt::format("change_threshold must be in (0, 1e6], found {}", change_threshold));
  if (!(change_model_error >= 0 && change_model_error <= 10))
    return fail(fmt::format("change_model_error must be in [0, 10], found {}", change_model_error));
  if (!(change_floor > 0 && change_floor <= 1)) return fail(fmt::format("change_floor must be in (0, 1], found {}", change_floor));
  return true;
}

SlidingWindowEstimator::SlidingWindowEstimator(std::unique_ptr<WindowSolver> solver, const SlidingWindowOptions& window,
                                               const ExcitationOptions& excitation)
    : solver_(std::move(solver)), dugoff_(solver_->FitsDugoff()), wo_(window), eo_(excitation),
      terms_(static_cast<std::size_t>(window.window)), usable_(static_cast<std::size_t>(window.window), 0) {
  Reset();
}

void SlidingWindowEstimator::ClearWindow() {
  count_ = 0;
  term_count_ = 0;
  in_window_ = 0;
  std::fill(usable_.begin(), usable_.end(), 0);
  solver_->Reset();
  ref_ok_ = false;
  g_up_ = g_down_ = 0;
  refilling_ = refit_due_ = false;
  pending_.reset();
}

void SlidingWindowEstimator::SetReference() {
  // A fit on the same road re-arms the test with what the sums have built
  // (with a small step a sum could otherwise never grow); after a restart
  // ClearWindow has emptied them.
  const bool armed = ref_ok_;
  ref_ok_ = false;
  if (!armed) {
    g_up_ = g_down_ = 0;
    up_start_ = down_start_ = count_;
  }
  // A fit to a short window (just after a change) generalises poorly to the
  // samples that follow; the test waits for half a second of samples.
  const std::size_t least = static_cast<std::size_t>(std::min<long long>(wo_.window, kWarmUpBoundEvery));
  if (!wo_.change_detection || !last_fit_.ok || !std::isfinite(last_fit_.mu) || !std::isfinite(last_fit_.stiffness_scale) ||
      window_.size() < least)
    return;
  ref_two_sided_ = last_.status == MuStatus::kConverged && last_.mu.has_value();
  if (ref_two_sided_) {
    ref_mu_ = last_fit_.mu;  // the fit's own mu, at which sigma is its RMS error
  } else if (last_.status == MuStatus::kLowerBound && last_.mu_lower && *last_.mu_lower > 0) {
    ref_mu_ = *last_.mu_lower;
  } else {
    return;
  }
  ref_k_ = last_fit_.stiffness_scale;
  ref_sigma_ = std::sqrt(2.0 * std::max(last_fit_.cost, 0.0) / static_cast<double>(window_.size()));
  ref_ok_ = std::isfinite(ref_sigma_);
}

bool SlidingWindowEstimator::ChangeTest(const DugoffTerm& t, long long* first) {
  const double model = dugoff_ ? DugoffWindow::Model(t, ref_mu_, ref_k_) : solver_->ModelForce(t, ref_mu_, ref_k_);
  const double scale = std::sqrt(ref_sigma_ * ref_sigma_ + Sq(wo_.change_model_error * model) + Sq(wo_.change_floor * t.a));
  // A force above the reference is judged on the lateral force alone, one
  // below it on the combined force: grip that braking or traction takes
  // lowers the lateral force without any change of road.
  const double z_up = (t.y - model) / scale;
  const double z_down = (t.f - model) / scale;
  // count_ is the index of the sample after this one: a sum that leaves zero
  // here dates the change to this sample, count_ - 1.
  if (g_up_ <= 0) up_start_ = count_ - 1;
  if (g_down_ <= 0) down_start_ = count_ - 1;
  g_up_ = ref_two_sided_ ? std::max(0.0, g_up_ + z_up - wo_.change_drift) : 0.0;
  g_down_ = std::max(0.0, g_down_ - z_down - wo_.change_drift);
  if (g_up_ > wo_.change_threshold) {
    *first = up_start_;
    return true;
  }
  if (g_down_ > wo_.change_threshold) {
    *first = down_start_;
    return true;
  }
  return false;
}

bool SlidingWindowEstimator::ConfirmsChange(const MuEstimate& before, const MuEstimate& after) {
  // After a converged estimate: any other road state (a class, or none).
  if (before.status == MuStatus::kConverged) {
    const int b = RoadStateIndex(before);
    return !(b >= 0 && RoadStateIndex(after) == b);
  }
  // After a bound b: the new road shows clearly less grip than b did, a
  // converged interval below it or a bound under kConfirmShare of it.
  if (!before.mu_lower || !(*before.mu_lower > 0)) return false;
  const double b = *before.mu_lower;
  if (after.status == MuStatus::kConverged) return after.mu_upper && *after.mu_upper < b;
  return after.mu_lower && *after.mu_lower < kConfirmShare * b;
}

void SlidingWindowEstimator::RestartFrom(long long first) {
  const long long span = std::min<long long>(count_, wo_.window);
  const long long keep = std::clamp<long long>(count_ - first, 1, span);
  std::vector<char> flags(static_cast<std::size_t>(keep));
  std::size_t usable = 0;
  for (long long i = 0; i < keep; ++i) {
    flags[static_cast<std::size_t>(i)] = usable_[static_cast<std::size_t>((count_ - keep + i) % wo_.window)];
    usable += static_cast<std::size_t>(flags[static_cast<std::size_t>(i)]);
  }
  std::vector<DugoffTerm> kept(usable);
  for (std::size_t i = 0; i < usable; ++i)
    kept[i] = terms_[static_cast<std::size_t>((term_count_ - static_cast<long long>(usable) + static_cast<long long>(i)) % wo_.window)];
  ClearWindow();
  std::size_t next = 0;
  for (const char f : flags) {
    usable_[static_cast<std::size_t>(count_ % wo_.window)] = f;
    if (f) {
      terms_[static_cast<std::size_t>(term_count_ % wo_.window)] = kept[next++];
      ++term_count_;
      ++in_window_;
    }
    ++count_;
  }
  refilling_ = count_ < wo_.window;
  refit_due_ = true;
}

MuEstimate SlidingWindowEstimator::PartialBound() {
  BuildWindow();
  MuEstimate e;
  e.fresh = true;
  e.samples_used = window_.size();
  e.samples_skipped = skipped_;
  if (window_.empty()) {
    e.status = MuStatus::kNoData;
    return e;
  }
  e.status = MuStatus::kLowerBound;
  e.mu_lower = LowerBoundOf(window_.terms().data(), window_.size(), eo_.bound_quantile, WarmUpNoise(window_), ws_);
  e.evidence_from_s = window_.terms().front().t;
  e.evidence_to_s = window_.terms().back().t;
  return e;
}

void SlidingWindowEstimator::BuildWindow() {
  window_.Clear();
  const std::size_t cap = terms_.size();
  const std::size_t first = static_cast<std::size_t>((term_count_ - static_cast<long long>(in_window_)) % static_cast<long long>(cap));
  const std::size_t head = std::min(in_window_, cap - first);  // up to the ring's end, then from its start
  window_.Append(terms_.data() + first, terms_.data() + first + head);
  window_.Append(terms_.data(), terms_.data() + (in_window_ - head));
  if (wo_.weighted) window_.ApplyWeights();
}

void SlidingWindowEstimator::Reset() {
  memory_.Reset();
  ClearWindow();
  skipped_ = 0;
  last_ = MuEstimate{};
  last_fit_ = WindowFit{};
  last_verdict_ = ExcitationVerdict{};
}

MuEstimate SlidingWindowEstimator::Update(const TireSample& s) { return memory_.Apply(s, Claim(s)); }

MuEstimate SlidingWindowEstimator::Claim(const TireSample& s) {
  if (s.discontinuity && count_ > 0) {
    // The source restarted: the window begins again with this sample, and
    // the estimate from before it is withdrawn (no_data until the window
    // fills), and so is the solver's warm start.
    ClearWindow();
    last_ = MuEstimate{};
  }
  const std::size_t slot = static_cast<std::size_t>(count_ % wo_.window);
  const bool ok = IsUsable(s, wo_.alpha_min_rad);
  if (count_ >= wo_.window) in_window_ -= static_cast<std::size_t>(usable_[slot]);  // the sample leaving the window
  usable_[slot] = ok;
  bool change = false;
  long long first = 0;
  if (ok) {
    const DugoffTerm& term = terms_[static_cast<std::size_t>(term_count_ % wo_.window)] = DugoffWindow::TermOf(s);
    ++term_count_;
    ++in_window_;
    ++count_;
    change = ref_ok_ && ChangeTest(term, &first);
  } else {
    ++skipped_;
    ++count_;
  }
  auto timed_fit = [&] {
    SolveTimer timer;
    last_ = FitWindow();
    SetReference();
    last_.solved = true;
    timer.Stop(&last_.solve_ns, &last_.solve_cpu_ns);
    MuEstimate e = last_;
    last_.solved = false;  // the repeats between fits did not solve
    last_.solve_ns = last_.fit_ns = 0;
    last_.solve_cpu_ns = NAN;
    return e;
  };
  if (change) {
    // The road changed under the tire: what the window knew of the old road
    // is dropped and the estimate withdrawn; refit at once if the samples
    // since the change allow it.
    const MuEstimate before = last_;
    RestartFrom(first);
    if (in_window_ >= static_cast<std::size_t>(wo_.min_samples)) {
      refit_due_ = false;
      MuEstimate e = timed_fit();
      // A change of road is what the refit confirms; a refit that shows the
      // same road only revised the estimate.
      e.road_change = ConfirmsChange(before, e);
      return e;
    }
    // Too few samples since the change for a fit: a bound now, and the
    // confirmation waits for the refit.
    pending_ = before;
    last_ = PartialBound();
    return last_;
  }
  if (count_ >= wo_.window && (count_ - wo_.window) % wo_.step == 0) {
    refilling_ = refit_due_ = false;
    MuEstimate e = timed_fit();
    if (pending_) {
      e.road_change = ConfirmsChange(*pending_, e);
      pending_.reset();
    }
    return e;
  }
  if (refilling_ && count_ < wo_.window &&
      (count_ % kWarmUpBoundEvery == 0 || (refit_due_ && in_window_ >= static_cast<std::size_t>(wo_.min_samples)))) {
    // The window restarted at a change: fit what it holds, so the new road's
    // estimate does not wait for a whole window.
    if (in_window_ >= static_cast<std::size_t>(wo_.min_samples)) {
      refit_due_ = false;
      MuEstimate e = timed_fit();
      if (pending_) {
        e.road_change = ConfirmsChange(*pending_, e);
        pending_.reset();
      }
      return e;
    }
    last_ = PartialBound();
    return last_;
  }
  if (!refilling_ && count_ < wo_.window && count_ % kWarmUpBoundEvery == 0) {
    // Before the first window is full: what the samples so far show, a bound.
    if (in_window_ >= static_cast<std::size_t>(wo_.min_samples)) {
      BuildWindow();
      last_ = MuEstimate{};
      last_.status = MuStatus::kLowerBound;
      last_.mu_lower = LowerBoundOf(window_.terms().data(), window_.size(), eo_.bound_quantile, WarmUpNoise(window_), ws_);
      last_.fresh = true;
      last_.samples_used = window_.size();
      last_.samples_skipped = skipped_;
      return last_;
    }
  }
  MuEstimate e = last_;
  e.fresh = false;
  e.samples_skipped = skipped_;
  e.road_change = false;
  return e;
}

double WarmUpNoise(const DugoffWindow& w) {
  // No fit yet to tell the noise: the RMS deviation of the force from the
  // linear tire's over the samples that are still linear (below a tenth of
  // the top force ratio) would be one; the RMS difference of consecutive
  // forces, / sqrt(2), is simpler and does not depend on a tire model.
  const auto& t = w.terms();
  if (t.size() < 2) return 0.0;
  double s = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double d = t[i].f - t[i - 1].f;
    s += d * d;
  }
  return std::sqrt(s / (2.0 * static_cast<double>(t.size() - 1)));
}

MuEstimate SlidingWindowEstimator::FitWindow() {
  // Oldest first, so solvers see the samples in time order.
  BuildWindow();
  const DugoffTerm* terms = window_.terms().data();
  const std::size_t n = window_.size();
  MuEstimate e;
  e.fresh = true;
  e.samples_used = n;
  e.samples_skipped = skipped_;
  if (n > 0) {
    e.evidence_from_s = terms[0].t;
    e.evidence_to_s = terms[n - 1].t;
  }
  if (n < static_cast<std::size_t>(wo_.min_samples)) {
    last_fit_ = WindowFit{};  // no fit: nothing for the change test to refer to
    if (n > 0) e.mu_lower = LowerBoundOf(terms, n, eo_.bound_quantile, 0.0, ws_);
    e.status = MuStatus::kNoData;
    return e;
  }
  const double t0 = WallNs();
  last_fit_ = solver_->Fit(window_);
  e.fit_ns = WallNs() - t0;
  // The bound, with the fit's RMS force error taken as the noise to discount
  // (computed once: the excitation test below takes it as it is).
  e.mu_lower = LowerBoundOf(terms, n, eo_.bound_quantile, FitNoise(last_fit_.cost, n), ws_);
  e.iterations = last_fit_.iterations;
  e.final_cost = last_fit_.cost;
  if (!last_fit_.ok || !std::isfinite(last_fit_.mu)) {
    e.status = MuStatus::kDiverged;
    return e;
  }
  // Mean force error, the linear tire's cost (every sample on the lambda >= 1
  // branch, with the fitted stiffness) and the top breakpoint, in one pass.
  const DugoffWindow::FitSummary summary = window_.Summarise(last_fit_.mu, last_fit_.stiffness_scale);
  e.mean_force_error_n = summary.mean_abs_error;
  if (!dugoff_) {
    // The fitted model's own force error (Summarise's is Dugoff's).
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      sum += std::abs(solver_->ModelForce(terms[i], last_fit_.mu, last_fit_.stiffness_scale) - terms[i].y);
    e.mean_force_error_n = sum / static_cast<double>(n);
  }
  const double linear = summary.linear_cost;
  // The solver's own test says the window shows only a bound, or no sample
  // depends on mu at the solution (zero Jacobian), or mu explains nothing the
  // linear tire does not: the window shows only a bound.
  if (last_fit_.bound_only || last_fit_.mu >= last_fit_.stiffness_scale * summary.max_breakpoint ||
      linear - last_fit_.cost <= 1e-9 * linear + 1e-12) {
    e.status = MuStatus::kLowerBound;
    return e;
  }
  // An answer at an end of the solver's range: the data pushed the fit out of
  // it, so the number is the range's, not the data's.
  const auto [lo, hi] = solver_->Range();
  if (last_fit_.mu <= lo * (1 + 1e-9) || last_fit_.mu >= hi * (1 - 1e-9)) {
    e.status = MuStatus::kDiverged;
    return e;
  }
  last_verdict_ = AssessTerms(terms, n, last_fit_.stiffness_scale, *e.mu_lower, eo_, ws_);
  if (eo_.enabled) {
    if (!last_verdict_.determined) {
      e.status = MuStatus::kLowerBound;
      return e;
    }
    if (last_verdict_.Disagrees(last_fit_.mu)) {
      e.status = MuStatus::kLowerBound;
      e.mu_upper = last_fit_.mu;
      return e;
    }
    e.mu = last_verdict_.Clamp(last_fit_.mu);
    e.mu_upper = last_verdict_.mu_upper;
  } else {
    // The seed's behaviour: its number as it is, with the interval widened to hold it.
    e.mu = last_fit_.mu;
    e.mu_lower = std::min(*e.mu_lower, last_fit_.mu);
    e.mu_upper = std::isfinite(last_verdict_.mu_upper) ? std::max(last_verdict_.mu_upper, last_fit_.mu) : last_fit_.mu;
  }
  e.status = MuStatus::kConverged;
  return e;
}

}  // namespace mubench
