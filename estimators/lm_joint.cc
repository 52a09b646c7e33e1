#include "estimators/lm_joint.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/levenberg_marquardt.h"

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
  // Normal equations of the 2-parameter Gauss-Newton model.
  auto normal = [&w](double mu, double k) {
    LmNormal2 s;
    for (const auto& t : w.terms()) {
      const double r = DugoffWindow::Model(t, mu, k) - t.y;
      const double jm = DugoffWindow::ModelDmu(t, mu, k), jk = DugoffWindow::ModelDk(t, mu, k);
      s.hmm += t.w * jm * jm;
      s.hmk += t.w * jm * jk;
      s.hkk += t.w * jk * jk;
      s.gm += t.w * jm * r;
      s.gk += t.w * jk * r;
    }
    return s;
  };
  const LmControl c{o_.max_iterations, o_.residual_tol_n, o_.step_tol, o_.initial_damping, 10.0, 10.0, "zero Jacobian"};
  LmMuK([&w](double mu, double k) { return w.Cost(mu, k); }, normal, o_.bounds.mu_init, o_.k_init, static_cast<double>(w.size()),
        o_.bounds.mu_min, o_.bounds.mu_max, o_.k_min, o_.k_max, c, &fit);
  return fit;
}

std::unique_ptr<MuEstimator> CreateLmJoint(const OptionMap& options) {
  const auto o = ParseOptions<LmJointOptions>(options, "lm_joint");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<LmJointSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
