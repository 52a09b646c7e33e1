#pragma once
// `brush_lm`: the seed's window fit (Ghandour et al. 2010, eq. 5-14: one
// window, Levenberg-Marquardt from mu_init) with the brush tire instead of
// Dugoff, so that the choice of tire model is itself on the leaderboard.
//
// Model (Fiala 1954; Pacejka, Tire and Vehicle Dynamics, ch. 3, the brush
// model with a parabolic pressure and one friction coefficient), per sample,
// with t = tan(alpha), y = -sign(t) Fy (the force in the direction the tire
// pushes: positive alpha gives negative Fy), phi = k C |t| (k the stiffness
// scale, 1 unless fit_stiffness) and theta = phi / (3 mu Fz):
//   theta <  1:  y_model = mu Fz (1 - (1 - theta)^3)
//                        = phi - phi^2 / (3 mu Fz) + phi^3 / (27 mu^2 Fz^2)
//   theta >= 1:  y_model = mu Fz                    (full sliding, |t| >= 3 mu Fz / (k C))
//   dy/dmu = Fz theta^2 (3 - 2 theta)   (Fz beyond full sliding; >= 0, continuous)
//   dy/dk  = 3 mu Fz theta (1 - theta)^2 / k   (0 beyond full sliding)
// L(mu) = 1/2 sum_k (y_model_k - y_k)^2, the same cost shape as the seed's.
// The formula family is core/brush.cc's (sliding_friction_ratio 1, no load
// factor on the peak); it is written again here, from the terms the window
// already holds, and tests/test_brush_lm.cc compares the two.
//
// Combined slip: the cost is lateral only, as the Dugoff window's is (the
// sample's Fx is not a slip, and the isotropic brush needs the slip).
// Where the source has Fx, the adapter's bound and excitation test use the
// combined force, as for every window solver.
//
// Honesty. Unlike Dugoff, every sample with alpha != 0 depends on mu (no
// breakpoint above which the force is exactly linear), but at small
// utilisation u = |y| / (mu Fz) the dependence is weak: dy/dmu / Fz =
// theta^2 (3 - 2 theta) is 0.11 at u = 0.5 and 0.03 at u = 0.25. A fit that
// never sees the tire use much of its grip is a bound, whatever its
// residual. So the solver marks the fit `bound_only` (the adapter then
// reports `lower_bound`, with the model-free bound) when
//   - the fitted tire's largest utilisation over the window,
//     max_k 1 - (1 - min(theta_k, 1))^3, is below min_utilisation (0.5:
//     DESIGN.md's "more than about half of its grip"); or
//   - the fit's relative standard error of mu, from the Fisher information
//     of the Gauss-Newton model with the fit's RMS residual as the noise
//     (sigma / (mu sqrt(J'J)), in the joint fit the mu entry of the
//     inverse of the 2x2 information), exceeds max_relative_error (0.1):
//     the cost is too flat in mu for the scatter of the data.
// The adapter's other tests stay: its Dugoff "no sample depends on mu" test
// (mu above every 2 C|t| / Fz) is implied by the first rule (it is brush
// utilisation 0.42), a fit no better than the linear tire's is a bound, an
// answer at an end of [mu_min, mu_max] is `diverged`, and the shared,
// model-free excitation test (the plateau) decides the rest. The change test
// compares new samples with the fitted brush tire (ModelForce).
#include <memory>

#include "core/mu_estimator.h"
#include "estimators/excitation.h"
#include "estimators/sliding_window.h"
#include "estimators/window_solver.h"

namespace mubench {

struct LmControl;  // estimators/levenberg_marquardt.h

struct BrushLmOptions {
  SlidingWindowOptions window;
  ExcitationOptions excitation;
  SolverBounds bounds;
  int max_iterations = 100;        ///< iterations before giving up (status diverged)
  double residual_tol_n = 1e-9;    ///< stop when the RMS force error is below this (N)
  double step_tol = 1e-12;         ///< stop when every |step| <= step_tol (1 + |x|)
  double initial_damping = 1e-3;   ///< Marquardt lambda at the start (1)
  double damping_up = 10.0;        ///< factor on lambda after a rejected step
  double damping_down = 10.0;      ///< divisor of lambda after an accepted step
  bool fit_stiffness = false;      ///< fit a cornering-stiffness scale k jointly with mu (2x2 LM, as lm_joint)
  double k_init = 1.0;             ///< fit_stiffness: initial stiffness scale (1)
  double k_min = 0.5;              ///< fit_stiffness: bounds of the stiffness scale (1)
  double k_max = 1.5;
  double min_utilisation = 0.5;    ///< the fitted tire must use at least this share of its grip on some sample, else a bound (1)
  double max_relative_error = 0.1; ///< largest relative standard error of mu (Fisher information, RMS residual as noise) for an answer (1)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class BrushLmSolver : public WindowSolver {
 public:
  explicit BrushLmSolver(const BrushLmOptions& o) : o_(o) {}
  WindowFit Fit(const DugoffWindow& w) override;
  std::pair<double, double> Range() const override { return {o_.bounds.mu_min, o_.bounds.mu_max}; }
  bool FitsDugoff() const override { return false; }
  double ModelForce(const DugoffTerm& t, double mu, double k) const override { return Model(t, mu, k); }

  /// y_model of one term (the brush force in the direction the tire pushes)
  /// and its derivatives in mu and in the stiffness scale k.
  static double Model(const DugoffTerm& t, double mu, double k = 1.0);
  static double ModelDmu(const DugoffTerm& t, double mu, double k = 1.0);
  static double ModelDk(const DugoffTerm& t, double mu, double k = 1.0);
  /// 1/2 sum of squared force errors of the window.
  static double Cost(const DugoffWindow& w, double mu, double k = 1.0);
  /// The model's largest utilisation over the window, max 1 - (1 - min(theta, 1))^3.
  static double MaxUtilisation(const DugoffWindow& w, double mu, double k = 1.0);

 private:
  WindowFit FitMu(const DugoffWindow& w) const;
  LmControl Control() const;
  WindowFit FitJoint(const DugoffWindow& w) const;
  /// Applies the honesty rules to a finished fit (sets bound_only and says why).
  void Judge(const DugoffWindow& w, WindowFit* fit) const;

  BrushLmOptions o_;
};

std::unique_ptr<MuEstimator> CreateBrushLm(const OptionMap& options);

}  // namespace mubench
