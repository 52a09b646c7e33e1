#include "estimators/lm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

void LmOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  bounds.Bind(b);
  b.Add("max_iterations", &max_iterations, "iterations before giving up (status diverged)");
  b.Add("residual_tol_n", &residual_tol_n, "stop when the RMS force error is below this (N)");
  b.Add("step_tol", &step_tol, "stop when |delta mu| <= step_tol (1 + |mu|)");
  b.Add("initial_damping", &initial_damping, "Marquardt damping lambda at the start");
  b.Add("damping_up", &damping_up, "factor on lambda after a rejected step");
  b.Add("damping_down", &damping_down, "divisor of lambda after an accepted step");
  b.Add("warm_start", &warm_start, "start from the previous window's solution instead of mu_init (may find another local minimum)");
}

bool LmOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error) || !bounds.IsValid(error)) return false;
  if (max_iterations < 1 || !(residual_tol_n >= 0) || !(step_tol > 0) || !(initial_damping > 0) || !(damping_up > 1) ||
      !(damping_down > 1)) {
    if (error) *error = "max_iterations >= 1, residual_tol_n >= 0, step_tol > 0, initial_damping > 0, damping_up > 1, damping_down > 1";
    return false;
  }
  return true;
}

WindowFit LmSolver::Fit(const DugoffWindow& w) {
  WindowFit fit;
  double mu = o_.bounds.mu_init;
  double lambda = o_.initial_damping;
  double g = 0, h = 0;  // J' eps and J'J at mu
  double cost = 0;
  bool started = false;
  if (o_.warm_start && has_previous_) {
    // From the last solution, unless no sample of this window depends on mu
    // there (a flat start would end at once): then from mu_init, as cold.
    const double mu_warm = std::clamp(previous_mu_, o_.bounds.mu_min, o_.bounds.mu_max);
    cost = w.CostGradientCurvature(mu_warm, &g, &h);
    started = h != 0.0;
    if (started) mu = mu_warm;
  }
  if (!started) cost = w.CostGradientCurvature(mu, &g, &h);
  const double n = static_cast<double>(w.size());
  for (int it = 1; it <= o_.max_iterations; ++it) {
    fit.iterations = it;
    if (std::sqrt(2.0 * cost / n) < o_.residual_tol_n) {
      fit.message = "residual below tolerance";
      fit.ok = true;
      break;
    }
    if (h == 0.0) {
      fit.message = "zero Jacobian: no sample depends on mu";
      fit.ok = true;
      break;
    }
    // Damped steps until one lowers the cost (or the damping gives up). Each
    // trial evaluates cost, gradient and curvature in one pass over the window.
    bool accepted = false;
    double step = 0;
    const double cost_before = cost;
    while (lambda < 1e16) {
      step = -g / (h * (1.0 + lambda));
      const double mu_new = std::clamp(mu + step, o_.bounds.mu_min, o_.bounds.mu_max);
      step = mu_new - mu;
      double g_new = 0, h_new = 0;
      const double cost_new = w.CostGradientCurvature(mu_new, &g_new, &h_new);
      if (cost_new <= cost) {
        mu = mu_new;
        cost = cost_new;
        g = g_new;
        h = h_new;
        lambda = std::max(lambda / o_.damping_down, 1e-12);
        accepted = true;
        break;
      }
      lambda *= o_.damping_up;
    }
    const bool stalled = accepted && cost_before - cost <= 1e-15 * cost_before;
    if (!accepted || stalled || std::abs(step) <= o_.step_tol * (1.0 + std::abs(mu))) {
      fit.message = !accepted ? "no step lowers the cost" : stalled ? "cost no longer decreases" : "step below tolerance";
      fit.ok = true;
      break;
    }
    if (it == o_.max_iterations) fit.message = "iteration limit reached";
  }
  fit.mu = mu;
  fit.cost = cost;
  has_previous_ = fit.ok && std::isfinite(mu);
  previous_mu_ = mu;
  return fit;
}

std::unique_ptr<MuEstimator> CreateLm(const OptionMap& options) {
  const auto o = ParseOptions<LmOptions>(options, "lm");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<LmSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
