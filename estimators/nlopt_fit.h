#pragma once
// `nlopt`: the seed's cost through NLopt, bounded, from the same start. The
// algorithm is an option: gradient-based (LD_MMA, LD_SLSQP, LD_LBFGS, with the
// analytic gradient) or derivative-free (LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD,
// LN_SBPLX). NLopt's positive result codes (success, ftol, xtol, stopval) give a
// fit; MAXEVAL/MAXTIME, negative codes and NLopt's exceptions (roundoff
// limited, forced stop, invalid arguments, out of memory) give diverged.
#include <memory>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct NloptOptions {
  SlidingWindowOptions window = SeedCostWindow();  ///< unweighted: the seed's cost
  ExcitationOptions excitation;
  SolverBounds bounds;
  std::string algorithm = "LD_MMA";  ///< NLopt algorithm name
  double xtol_rel = 1e-12;           ///< relative tolerance on mu
  double ftol_rel = 1e-15;           ///< relative tolerance on the cost
  int max_evaluations = 1000;        ///< cost evaluations before giving up (status diverged)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class NloptSolver : public WindowSolver {
 public:
  explicit NloptSolver(const NloptOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  std::pair<double, double> Range() const override { return {o_.bounds.mu_min, o_.bounds.mu_max}; }

 private:
  NloptOptions o_;
};

std::unique_ptr<MuEstimator> CreateNlopt(const OptionMap& options);

}  // namespace mubench
