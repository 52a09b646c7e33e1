#pragma once
// `lm`: the seed's Levenberg-Marquardt on the Dugoff model (Ghandour et al.
// 2010, eq. 5-14), written by hand. One parameter mu; the residual vector
// eps_k = Fy_dugoff(mu)_k - Fy_k, its Jacobian J_k = dFy_dugoff/dmu. Each
// iteration solves (J'J + lambda J'J) delta = -J' eps (Marquardt's scaling),
// accepts the step when the cost falls (lambda /= down) or raises lambda
// (lambda *= up) and retries. It stops when the RMS force error ||eps||/sqrt(n)
// falls below residual_tol_n, when the accepted step is below step_tol, when
// the cost no longer decreases (relative 1e-15), or at max_iterations. mu stays in [mu_min, mu_max]. A zero Jacobian (no sample in
// the mu-sensitive region) ends the iteration: the window shows only a bound.
// Each trial costs one pass over the window (cost, gradient and curvature
// together, DugoffWindow::CostGradientCurvature).
//
// warm_start (opt-in): start from the previous window's solution instead of
// mu_init. Overlapping windows (step << window) move the minimum little, so a
// warm solve needs a few iterations, not the cold one's eight or so; but it
// may settle in another local minimum than the seed's start from 0.01 (the
// comparison with `exact` is in docs/performance.md). A previous solution
// where no sample of the new window depends on mu (zero Jacobian) is not
// used: the fit starts cold. The estimator's Reset and a `discontinuity`
// sample forget it.
#include <memory>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct LmOptions {
  SlidingWindowOptions window = SeedCostWindow();  ///< unweighted: the seed's cost
  ExcitationOptions excitation;
  SolverBounds bounds;
  int max_iterations = 100;       ///< iterations before giving up (status diverged)
  double residual_tol_n = 1e-9;   ///< stop when the RMS force error is below this (N)
  double step_tol = 1e-12;        ///< stop when |delta mu| <= step_tol (1 + |mu|)
  double initial_damping = 1e-3;  ///< lambda at the start (1)
  double damping_up = 10.0;       ///< factor on lambda after a rejected step
  double damping_down = 10.0;     ///< divisor of lambda after an accepted step
  bool warm_start = false;        ///< start from the previous window's solution (false: mu_init, the seed's)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class LmSolver : public WindowSolver {
 public:
  explicit LmSolver(const LmOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  void Reset() override { has_previous_ = false; }
  std::pair<double, double> Range() const override { return {o_.bounds.mu_min, o_.bounds.mu_max}; }

 private:
  LmOptions o_;
  bool has_previous_ = false;  ///< warm_start: previous_mu_ holds the last window's solution
  double previous_mu_ = 0.0;
};

std::unique_ptr<MuEstimator> CreateLm(const OptionMap& options);

}  // namespace mubench
