#include "estimators/lm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/levenberg_marquardt.h"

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
  const LmControl c{o_.max_iterations, o_.residual_tol_n, o_.step_tol, o_.initial_damping, o_.damping_up, o_.damping_down,
              "zero Jacobian: no sample depends on mu"};
  LmMu([&w](double m, double* gm, double* hm) { return w.CostGradientCurvature(m, gm, hm); }, mu, cost, g, h, static_cast<double>(w.size()),
       o_.bounds.mu_min, o_.bounds.mu_max, c, &fit);
  has_previous_ = fit.ok && std::isfinite(fit.mu);
  previous_mu_ = fit.mu;
  return fit;
}

std::unique_ptr<MuEstimator> CreateLm(const OptionMap& options) {
  const auto o = ParseOptions<LmOptions>(options, "lm");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<LmSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
