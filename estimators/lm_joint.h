#pragma once
// `lm_joint`: two-parameter Levenberg-Marquardt on (mu, k), the Dugoff model
// with the cornering stiffness scaled by k: Fy = -k C tan(a) f(lambda),
// lambda = mu Fz / (2 k C |tan a|). A tire softer than its nominal stiffness
// (load, wear, pressure) then shows as k < 1 instead of as a low mu (the
// stiffness trap, DESIGN.md). In the linear range k is determined and mu is
// not: the mu column of the Jacobian is zero and the window gives a bound.
#include <memory>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct LmJointOptions {
  SlidingWindowOptions window;
  ExcitationOptions excitation;
  SolverBounds bounds;
  double k_init = 1.0;            ///< initial stiffness scale (1)
  double k_min = 0.5;             ///< bounds of the stiffness scale (1)
  double k_max = 1.5;
  int max_iterations = 200;       ///< iterations before giving up (status diverged)
  double step_tol = 1e-12;        ///< stop when the step is below step_tol (1 + |x|)
  double residual_tol_n = 1e-6;   ///< stop when the RMS force error is below this (N)
  double initial_damping = 1e-3;  ///< Marquardt lambda at the start

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class LmJointSolver : public WindowSolver {
 public:
  explicit LmJointSolver(const LmJointOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  std::pair<double, double> Range() const override { return {o_.bounds.mu_min, o_.bounds.mu_max}; }

 private:
  LmJointOptions o_;
};

std::unique_ptr<MuEstimator> CreateLmJoint(const OptionMap& options);

}  // namespace mubench
