#include "estimators/sliding_window.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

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
}

bool SlidingWindowOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (window < 1 || window > 1000000) return fail(fmt::format("window must be 1 to 1000000 samples, found {}", window));
  if (step < 1) return fail(fmt::format("step must be at least 1, found {}", step));
  if (!(alpha_min_rad >= 0 && alpha_min_rad < 0.5)) return fail(fmt::format("alpha_min_rad must be in [0, 0.5), found {}", alpha_min_rad));
  if (min_samples < 1) return fail("min_samples must be at least 1");
  return true;
}

SlidingWindowEstimator::SlidingWindowEstimator(std::unique_ptr<WindowSolver> solver, const SlidingWindowOptions& window,
                                               const ExcitationOptions& excitation)
    : solver_(std::move(solver)), wo_(window), eo_(excitation),
      terms_(static_cast<std::size_t>(window.window)), usable_(static_cast<std::size_t>(window.window), 0) {
  Reset();
}

void SlidingWindowEstimator::ClearWindow() {
  count_ = 0;
  term_count_ = 0;
  in_window_ = 0;
  std::fill(usable_.begin(), usable_.end(), 0);
  solver_->Reset();
}

void SlidingWindowEstimator::BuildWindow() {
  window_.Clear();
  const std::size_t cap = terms_.size();
  const std::size_t first = static_cast<std::size_t>((term_count_ - static_cast<long long>(in_window_)) % static_cast<long long>(cap));
  const std::size_t head = std::min(in_window_, cap - first);  // up to the ring's end, then from its start
  window_.Append(terms_.data() + first, terms_.data() + first + head);
  window_.Append(terms_.data(), terms_.data() + (in_window_ - head));
}

void SlidingWindowEstimator::Reset() {
  ClearWindow();
  skipped_ = 0;
  last_ = MuEstimate{};
  last_fit_ = WindowFit{};
  last_verdict_ = ExcitationVerdict{};
}

MuEstimate SlidingWindowEstimator::Update(const TireSample& s) {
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
  if (ok) {
    terms_[static_cast<std::size_t>(term_count_ % wo_.window)] = DugoffWindow::TermOf(s);
    ++term_count_;
    ++in_window_;
  } else {
    ++skipped_;
  }
  ++count_;
  if (count_ >= wo_.window && (count_ - wo_.window) % wo_.step == 0) {
    const auto t0 = std::chrono::steady_clock::now();
    last_ = FitWindow();
    last_.solved = true;
    last_.solve_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    MuEstimate e = last_;
    last_.solved = false;  // the repeats between fits did not solve
    last_.solve_ns = last_.fit_ns = 0;
    return e;
  }
  if (count_ < wo_.window && count_ % kWarmUpBoundEvery == 0) {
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
  if (n < static_cast<std::size_t>(wo_.min_samples)) {
    if (n > 0) e.mu_lower = LowerBoundOf(terms, n, eo_.bound_quantile, 0.0, ws_);
    e.status = MuStatus::kNoData;
    return e;
  }
  const auto t0 = std::chrono::steady_clock::now();
  last_fit_ = solver_->Fit(window_);
  e.fit_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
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
  const double linear = summary.linear_cost;
  // No sample depends on mu at the solution (zero Jacobian), or mu explains
  // nothing the linear tire does not: the window shows only a bound.
  if (last_fit_.mu >= last_fit_.stiffness_scale * summary.max_breakpoint ||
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
