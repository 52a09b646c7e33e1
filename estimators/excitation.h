#pragma once
// The excitation test shared by every estimator: does the data determine mu,
// or only a lower bound? (DESIGN.md, "The physics every part must respect".)
//
// A Dugoff fit always returns a number; on a weakly excited window of a real
// tire it is a confident wrong number (often half the true mu). So the test
// looks at the data, not at the solver:
//  0. force: the most loaded samples (largest |Fy|/Fz, the top `top_fraction`)
//     must carry a real lateral force, median |Fy|/Fz >= min_force_ratio; on a
//     straight road they are noise.
//  1. saturation: their median ratio of observed force to the linear tire's
//     force k C|tan alpha|, where k is the tire's own stiffness seen at small
//     slip in the same window (|Fy|/Fz at 5-30 % of the top samples', clamped
//     to 0.75-1.05). A tire in its linear
//     range gives ~1 whatever its stiffness; load transfer moves it by up to
//     30 % (the inner tire is softer, MF 5.2), so only a tire near its limit
//     falls below max_linear_ratio (0.58: a Magic Formula tire at about 95 %
//     of its grip).
//  2. utilisation: the same samples' median |Fy| / (mu_hat Fz) must reach
//     min_utilisation; below 0.5 no Dugoff sample depends on mu.
//  3. improvement: the fit must explain at least min_improvement of the
//     linear tire's squared error; otherwise the curvature is noise.
// When any fails, the estimate becomes `lower_bound`. The bound itself is
// model-free: mu >= |Fy| / Fz, taken at a high quantile after removing twice
// the fit's RMS force error, so that neither outliers nor noise lift it.
#include <cstddef>
#include <string>
#include <vector>

#include "core/options.h"
#include "estimators/dugoff_window.h"

namespace mubench {

struct ExcitationOptions {
  bool enabled = true;               ///< false: the seed's behaviour (only a zero Jacobian gives lower_bound)
  double max_linear_ratio = 0.58;    ///< saturation needed (force / linear force, 1)
  double min_force_ratio = 0.03;     ///< median |Fy| / Fz of the top samples needed (1)
  double top_fraction = 0.05;        ///< share of samples, by |Fy|/Fz, that saturation looks at
  int min_top_samples = 10;          ///< at least this many samples in that share
  double min_utilisation = 0.5;      ///< |Fy| / (mu_hat Fz) needed (1)
  double min_improvement = 0.3;      ///< share of the linear tire's squared error the fit must remove
  double bound_quantile = 0.98;      ///< quantile of |Fy| / Fz taken as the lower bound
  int online_memory = 2000;          ///< online estimators: usable samples the test looks back over
  int online_assess_every = 426;     ///< online estimators: samples between two runs of the test (1 s at 426 Hz)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

struct ExcitationVerdict {
  bool determined = false;
  double mu_lower = 0.0;
  double saturation = 1.0;   ///< criterion 1's value
  double utilisation = 0.0;  ///< criterion 2's value
  double force_ratio = 0.0;  ///< median |Fy| / Fz of the top samples
  double improvement = 0.0;  ///< criterion 3's value
  double stiffness_seen = 1.0;  ///< the window's own small-slip stiffness scale
};

/// Assesses a fitted window. `mu_hat` and `k_hat` are the fit's estimates.
ExcitationVerdict AssessWindow(const DugoffWindow& w, double mu_hat, double k_hat, double linear_cost,
                               double fit_cost, const ExcitationOptions& o);

/// The model-free bound over a window: quantile q of (|Fy| - 2 noise_n) / Fz,
/// where noise_n is the RMS force error of the fit (so noise on small forces,
/// as on ice, does not lift the bound above the truth).
double WindowLowerBound(const DugoffWindow& w, double q, double noise_n = 0.0);

/// The same test for online estimators: the last `online_memory` usable
/// samples are kept, and every `online_assess_every` samples AssessWindow runs
/// over them with the current estimate; the verdict holds until the next run.
class OnlineExcitation {
 public:
  explicit OnlineExcitation(const ExcitationOptions& o);
  void Reset();
  void Add(const DugoffTerm& t);
  /// True when enough samples arrived since the last assessment.
  bool Due() const { return since_ >= o_.online_assess_every; }
  /// Runs the test (or, when the options disable it, only the lower bound).
  void Assess(double mu_hat, double k_hat = 1.0);
  bool has_verdict() const { return has_verdict_; }
  const ExcitationVerdict& verdict() const { return verdict_; }

 private:
  ExcitationOptions o_;
  std::vector<DugoffTerm> ring_;
  std::size_t next_ = 0, size_ = 0;
  int since_ = 0;
  DugoffWindow window_;
  bool has_verdict_ = false;
  ExcitationVerdict verdict_;
};

}  // namespace mubench
