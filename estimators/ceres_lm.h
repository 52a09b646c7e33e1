#pragma once
// `ceres_lm`: the seed's cost through Ceres Solver: one parameter block (mu)
// with bounds, one residual per sample (automatic differentiation of the
// Dugoff branch), Levenberg-Marquardt trust region, dense QR. Ceres'
// termination maps to statuses: CONVERGENCE -> a fit (then the same
// zero-Jacobian and excitation tests as every window solver),
// NO_CONVERGENCE / FAILURE / USER_FAILURE -> diverged, with Ceres' message.
#include <memory>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct CeresLmOptions {
  SlidingWindowOptions window = SeedCostWindow();  ///< unweighted: the seed's cost
  ExcitationOptions excitation;
  SolverBounds bounds;
  int max_iterations = 100;            ///< Ceres max_num_iterations
  double function_tolerance = 1e-14;   ///< relative cost change to stop (Ceres)
  double parameter_tolerance = 1e-12;  ///< relative step to stop (Ceres)
  double gradient_tolerance = 1e-14;   ///< Ceres' gradient tolerance

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class CeresLmSolver : public WindowSolver {
 public:
  explicit CeresLmSolver(const CeresLmOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  std::pair<double, double> Range() const override { return {o_.bounds.mu_min, o_.bounds.mu_max}; }

 private:
  CeresLmOptions o_;
};

std::unique_ptr<MuEstimator> CreateCeresLm(const OptionMap& options);

}  // namespace mubench
