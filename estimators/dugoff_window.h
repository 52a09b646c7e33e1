#pragma once
// The seed's cost over a window of samples (eq. 5): L(mu) = 1/2 sum_k
// (Fy_dugoff(mu)_k - Fy_k)^2, in a form every window solver shares.
//
// Per sample, with t = tan(alpha), s = sign(t), y = -s Fy (the force in the
// direction the tire pushes), lin = C |t| (the linear tire's force) and the
// breakpoint mu* = 2 C |t| / Fz (where lambda = 1):
//   mu <  mu*:  y_model = a mu - b mu^2,  a = Fz,  b = Fz^2 / (4 C |t|)   (lambda < 1)
//   mu >= mu*:  y_model = lin                                          (lambda >= 1)
// The two branches meet with equal value and zero slope at mu*, so the cost is
// continuously differentiable and piecewise quartic in mu (DESIGN.md).
#include <vector>

#include "core/mu_estimator.h"

namespace mubench {

struct DugoffTerm {
  double a;           ///< Fz (N)
  double b;           ///< Fz^2 / (4 C |tan alpha|) (N)
  double y;           ///< -sign(tan alpha) Fy (N)
  double lin;         ///< C |tan alpha| (N)
  double breakpoint;  ///< 2 C |tan alpha| / Fz
  double fx = 0.0;    ///< |Fx| (N): grip already taken longitudinally
  // Made once per sample (TermOf), so that the excitation test and the bound
  // do not recompute them at every window that holds the sample.
  double f = 0.0;        ///< |F| = hypot(y, fx) (N): the combined force
  double x = 0.0;        ///< lin / Fz: the linear tire's force ratio (slip demand)
  double f_ratio = 0.0;  ///< |F| / Fz: the combined force ratio
  double t = 0.0;        ///< the sample's time (s): a window's evidence span
  // The source's uncertainty (TireSample::var_*; 0 where it gives none, as
  // for the truth and a hub's measured forces): errors in variables.
  double var_x = 0.0;    ///< variance of x from the slip angle's and the load's (1)
  double var_f = 0.0;    ///< effective variance of y against the model (N^2): Fy's, and the slip angle's through the curve's slope
  double w = 1.0;        ///< fit weight (ApplyWeights; 1: the seed's unweighted cost)
};

class DugoffWindow {
 public:
  void Clear() { terms_.clear(); }
  /// Adds a sample; the caller has checked IsUsable().
  void Add(const TireSample& s);
  void AddTerm(const DugoffTerm& t) { terms_.push_back(t); }
  /// Appends the terms [first, last) (a block of a ring of terms, in time order).
  void Append(const DugoffTerm* first, const DugoffTerm* last) { terms_.insert(terms_.end(), first, last); }
  /// The term of one sample (the caller has checked IsUsable()).
  static DugoffTerm TermOf(const TireSample& s);
  /// Sets each term's fit weight from its effective variance var_f:
  /// w = clamp(v_h / var_f, 1/kMaxWeightRatio, kMaxWeightRatio), v_h the
  /// harmonic mean of var_f over the window, so that the weights average
  /// about 1 and the cost stays in N^2. A window with any term without a
  /// positive variance (the truth, measured forces) keeps w = 1 everywhere.
  void ApplyWeights();
  static constexpr double kMaxWeightRatio = 10.0;
  std::size_t size() const { return terms_.size(); }
  bool empty() const { return terms_.empty(); }
  const std::vector<DugoffTerm>& terms() const { return terms_; }

  /// y_model of one term and its derivative in mu, for stiffness scale k
  /// (C -> k C: lin -> k lin, b -> b / k, breakpoint -> k breakpoint).
  static double Model(const DugoffTerm& t, double mu, double k = 1.0);
  static double ModelDmu(const DugoffTerm& t, double mu, double k = 1.0);
  static double ModelDk(const DugoffTerm& t, double mu, double k = 1.0);

  double Cost(double mu, double k = 1.0) const;
  /// dL/dmu and the Gauss-Newton curvature sum (dy/dmu)^2, in one pass.
  void GradientAndCurvature(double mu, double* gradient, double* curvature) const;
  /// Cost, gradient and curvature in one pass (k = 1): what one LM trial needs.
  double CostGradientCurvature(double mu, double* gradient, double* curvature) const;
  /// Cost of the linear tire (every sample on the lambda >= 1 branch), stiffness k C.
  double LinearCost(double k = 1.0) const;
  double MeanAbsError(double mu, double k = 1.0) const;
  /// Largest breakpoint: above it no sample depends on mu.
  double MaxBreakpoint() const;

  /// MeanAbsError(mu, k), LinearCost(k) and MaxBreakpoint() in one pass, each
  /// summed in the same order as those functions (equal to them exactly).
  struct FitSummary {
    double mean_abs_error = 0.0, linear_cost = 0.0, max_breakpoint = 0.0;
  };
  FitSummary Summarise(double mu, double k = 1.0) const;

 private:
  std::vector<DugoffTerm> terms_;
};

}  // namespace mubench
