#pragma once
// The hand-written Levenberg-Marquardt iterations of the window solvers (the
// seed's, Ghandour et al. 2010 eq. 6-14, and its two-parameter extension),
// shared by the solvers that differ only in the tire model they evaluate:
// lm and brush_lm (mu), lm_joint and brush_lm with fit_stiffness (mu and a
// stiffness scale k). Templates on the evaluation, so that each solver's
// model is inlined into the loop.
#include <algorithm>
#include <cmath>
#include <string>

#include "estimators/window_solver.h"

namespace mubench {

/// Stopping and damping of one LM run.
struct LmControl {
  int max_iterations = 100;
  double residual_tol_n = 1e-9;   ///< stop when the RMS force error is below this (N)
  double step_tol = 1e-12;        ///< stop when every |step| <= step_tol (1 + |x|)
  double initial_damping = 1e-3;  ///< lambda at the start
  double damping_up = 10.0;       ///< factor on lambda after a rejected step
  double damping_down = 10.0;     ///< divisor of lambda after an accepted step
  const char* zero_jacobian = "zero Jacobian";  ///< the message when J'J is 0
};

/// Marquardt's one-parameter iteration on mu from `mu` (whose cost, J'eps and
/// J'J are `cost`, `g`, `h`) over `n` samples, mu clamped to [mu_min, mu_max].
/// `eval(mu, &g, &h)` returns 1/2 sum eps^2 and sets J'eps and J'J. Fills
/// fit->iterations, ok, message, mu and cost.
template <class Eval>
void LmMu(const Eval& eval, double mu, double cost, double g, double h, double n, double mu_min, double mu_max, const LmControl& c,
          WindowFit* fit) {
  double lambda = c.initial_damping;
  for (int it = 1; it <= c.max_iterations; ++it) {
    fit->iterations = it;
    if (std::sqrt(2.0 * cost / n) < c.residual_tol_n) {
      fit->message = "residual below tolerance";
      fit->ok = true;
      break;
    }
    if (h == 0.0) {
      fit->message = c.zero_jacobian;
      fit->ok = true;
      break;
    }
    // Damped steps until one lowers the cost (or the damping gives up). Each
    // trial evaluates cost, gradient and curvature in one pass over the window.
    bool accepted = false;
    double step = 0;
    const double cost_before = cost;
    while (lambda < 1e16) {
      step = -g / (h * (1.0 + lambda));
      const double mu_new = std::clamp(mu + step, mu_min, mu_max);
      step = mu_new - mu;
      double g_new = 0, h_new = 0;
      const double cost_new = eval(mu_new, &g_new, &h_new);
      if (cost_new <= cost) {
        mu = mu_new;
        cost = cost_new;
        g = g_new;
        h = h_new;
        lambda = std::max(lambda / c.damping_down, 1e-12);
        accepted = true;
        break;
      }
      lambda *= c.damping_up;
    }
    const bool stalled = accepted && cost_before - cost <= 1e-15 * cost_before;
    if (!accepted || stalled || std::abs(step) <= c.step_tol * (1.0 + std::abs(mu))) {
      fit->message = !accepted ? "no step lowers the cost" : stalled ? "cost no longer decreases" : "step below tolerance";
      fit->ok = true;
      break;
    }
    if (it == c.max_iterations) fit->message = "iteration limit reached";
  }
  fit->mu = mu;
  fit->cost = cost;
}

/// The Gauss-Newton normal equations of the two-parameter model at (mu, k).
struct LmNormal2 {
  double hmm = 0, hmk = 0, hkk = 0, gm = 0, gk = 0;
};

/// The two-parameter iteration on (mu, k) from (mu_init, k_init): each
/// iteration forms the normal equations at the current point (`normal(mu,
/// k)`), solves (H + lambda diag H) d = -g with a floor on the diagonal (a
/// zero column when every sample slides), clamps to the bounds and accepts
/// the step when `cost(mu, k)` does not rise. Fills fit->iterations, ok,
/// message, mu, stiffness_scale and cost.
template <class Cost, class Normal>
void LmMuK(const Cost& cost_of, const Normal& normal, double mu, double k, double n, double mu_min, double mu_max, double k_min, double k_max,
           const LmControl& c, WindowFit* fit) {
  double lambda = c.initial_damping;
  double cost = cost_of(mu, k);
  for (int it = 1; it <= c.max_iterations; ++it) {
    fit->iterations = it;
    if (std::sqrt(2.0 * cost / n) < c.residual_tol_n) {
      fit->message = "residual below tolerance";
      fit->ok = true;
      break;
    }
    const LmNormal2 s = normal(mu, k);
    if (s.hmm == 0.0 && s.hkk == 0.0) {
      fit->message = c.zero_jacobian;
      fit->ok = true;
      break;
    }
    bool accepted = false;
    double dm = 0, dk = 0;
    const double cost_before = cost;
    while (lambda < 1e16) {
      const double a11 = s.hmm * (1 + lambda) + 1e-12 * (s.hkk + 1.0), a22 = s.hkk * (1 + lambda) + 1e-12 * (s.hmm + 1.0);
      const double det = a11 * a22 - s.hmk * s.hmk;
      dm = (-s.gm * a22 + s.gk * s.hmk) / det;
      dk = (-s.gk * a11 + s.gm * s.hmk) / det;
      const double mu_new = std::clamp(mu + dm, mu_min, mu_max);
      const double k_new = std::clamp(k + dk, k_min, k_max);
      dm = mu_new - mu;
      dk = k_new - k;
      const double cost_new = cost_of(mu_new, k_new);
      if (cost_new <= cost) {
        mu = mu_new;
        k = k_new;
        cost = cost_new;
        lambda = std::max(lambda / c.damping_down, 1e-12);
        accepted = true;
        break;
      }
      lambda *= c.damping_up;
    }
    const bool stalled = accepted && cost_before - cost <= 1e-15 * cost_before;
    if (!accepted || stalled || (std::abs(dm) <= c.step_tol * (1 + mu) && std::abs(dk) <= c.step_tol * (1 + k))) {
      fit->message = !accepted ? "no step lowers the cost" : stalled ? "cost no longer decreases" : "step below tolerance";
      fit->ok = true;
      break;
    }
    if (it == c.max_iterations) fit->message = "iteration limit reached";
  }
  fit->mu = mu;
  fit->stiffness_scale = k;
  fit->cost = cost;
}

}  // namespace mubench
