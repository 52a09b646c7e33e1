#pragma once
// Batch solvers fit mu (and possibly a stiffness scale) to one window of
// samples; SlidingWindowEstimator turns any of them into a MuEstimator.
#include <cmath>
#include <string>
#include <utility>

#include "core/options.h"
#include "estimators/dugoff_window.h"

namespace mubench {

struct WindowFit {
  double mu = NAN;
  double stiffness_scale = 1.0;  ///< fitted C_alpha scale (1 for mu-only solvers)
  bool ok = false;               ///< false: the solver failed (status diverged)
  int iterations = 0;
  double cost = 0.0;             ///< 1/2 sum of squared force errors at the solution (N^2)
  std::string message;           ///< the solver's own words on how it stopped
  /// The solver's own judgement that the window determines only a lower
  /// bound of mu (a model without Dugoff's breakpoints, where every sample
  /// depends on mu a little): the adapter reports lower_bound.
  bool bound_only = false;
};

/// Bounds and start shared by the iterative window solvers.
struct SolverBounds {
  double mu_init = 0.01;  ///< start of the iteration (the seed's choice)
  double mu_min = 0.01;   ///< lower bound of mu
  double mu_max = 2.0;    ///< upper bound of mu

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class WindowSolver {
 public:
  virtual ~WindowSolver() = default;
  virtual WindowFit Fit(const DugoffWindow& w) = 0;
  /// Forgets what earlier windows left (a warm start): the estimator resets,
  /// or its source restarted (a `discontinuity` sample). Stateless solvers
  /// need nothing.
  virtual void Reset() {}
  /// The range of mu the solver searches; an answer at either end is `diverged`.
  virtual std::pair<double, double> Range() const = 0;
  /// Whether the solver fits the Dugoff model (DugoffWindow::Model); one that
  /// fits another tire returns false and gives its force in ModelForce.
  virtual bool FitsDugoff() const { return true; }
  /// The fitted model's force (y, in the direction the tire pushes) of one
  /// term at (mu, k): the adapter's change test compares new samples with it.
  virtual double ModelForce(const DugoffTerm& t, double mu, double k) const { return DugoffWindow::Model(t, mu, k); }
};

}  // namespace mubench
