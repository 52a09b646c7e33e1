#include "estimators/lm_joint.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

void LmJointOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  bounds.Bind(b);
  b.Add("k_init", &k_init, "initial cornering-stiffness scale");
  b.Add("k_min", &k_min, "lower bound of the stiffness scale");
  b.Add("k_max", &k_max, "upper bound of the stiffness scale");
  b.Add("max_iterations", &max_iterations, "iterations before giving up (status diverged)");
  b.Add("step_tol", &step_tol, "stop when the step is below step_tol (1 + |x|)");
  b.Add("residual_tol_n", &residual_tol_n, "stop when the RMS force error is below this (N)");
  b.Add("initial_damping", &initial_damping, "Marquardt damping lambda at the start");
}

bool LmJointOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error) || !bounds.IsValid(error)) return false;
  if (!(k_min > 0 && k_min <= k_init && k_init <= k_max) || max_iterations < 1 || !(step_tol > 0) || !(initial_damping > 0)) {
    if (error) *error = "expected 0 < k_min <= k_init <= k_max, max_iterations >= 1, step_tol > 0, initial_damping > 0";
    return false;
  }
  return true;
}

WindowFit LmJointSolver::Fit(const DugoffWindow& w) {
  WindowFit fit;
  double mu = o_.bounds.mu_init, k = o_.k_init;
  double lambda = o_.initial_damping;
  double cost = w.Cost(mu, k);
  const double n = static_cast<double>(w.size());
  for (int it = 1; it <= o_.max_iterations; ++it) {
    fit.iterations = it;
    if (std::sqrt(2.0 * cost / n) < o_.residual_tol_n) {
      fit.message = "residual below tolerance";
      fit.ok = true;
      break;
    }
    // Normal equations of the 2-parameter Gauss-Newton model.
    double hmm = 0, hmk = 0, hkk = 0, gm = 0, gk = 0;
    for (const auto& t : w.terms()) {
      const double r = DugoffWindow::Model(t, mu, k) - t.y;
      const double jm = DugoffWindow::ModelDmu(t, mu, k), jk = DugoffWindow::ModelDk(t, mu, k);
      hmm += jm * jm;
      hmk += jm * jk;
      hkk += jk * jk;
      gm += jm * r;
      gk += jk * r;
    }
    if (hmm == 0.0 && hkk == 0.0) {
      fit.message = "zero Jacobian";
      fit.ok = true;
      break;
    }
    bool accepted = false;
    double dm = 0, dk = 0;
    const double cost_before = cost;
    while (lambda < 1e16) {
      // (H + lambda diag(H)) d = -g, with a floor on the diagonal for a zero mu column.
      const double a11 = hmm * (1 + lambda) + 1e-12 * (hkk + 1.0), a22 = hkk * (1 + lambda) + 1e-12 * (hmm + 1.0);
      const double det = a11 * a22 - hmk * hmk;
      dm = (-gm * a22 + gk * hmk) / det;
      dk = (-gk * a11 + gm * hmk) / det;
      const double mu_new = std::clamp(mu + dm, o_.bounds.mu_min, o_.bounds.mu_max);
      const double k_new = std::clamp(k + dk, o_.k_min, o_.k_max);
      dm = mu_new - mu;
      dk = k_new - k;
      const double cost_new = w.Cost(mu_new, k_new);
      if (cost_new <= cost) {
        mu = mu_new;
        k = k_new;
        cost = cost_new;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        break;
      }
      lambda *= 10.0;
    }
    const bool stalled = accepted && cost_before - cost <= 1e-15 * cost_before;
    if (!accepted || stalled || (std::abs(dm) <= o_.step_tol * (1 + mu) && std::abs(dk) <= o_.step_tol * (1 + k))) {
      fit.message = !accepted ? "no step lowers the cost" : stalled ? "cost no longer decreases" : "step below tolerance";
      fit.ok = true;
      break;
    }
    if (it == o_.max_iterations) fit.message = "iteration limit reached";
  }
  fit.mu = mu;
  fit.stiffness_scale = k;
  fit.cost = cost;
  return fit;
}

std::unique_ptr<MuEstimator> CreateLmJoint(const OptionMap& options) {
  const auto o = ParseOptions<LmJointOptions>(options, "lm_joint");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<LmJointSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
