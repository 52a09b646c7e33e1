#pragma once
// `slip_slope`: mu from the longitudinal slip curve under traction or braking
// (Gustafsson, Automatica 33(6) 1997; Rajamani et al., IEEE TCST 2012).
//
// Per sample rho = Fx / Fz (the normalised traction force) and the slip ratio
// kappa. Over a sliding window of samples:
//   1. The slip slope. Where the tire is in its linear range, rho = k (kappa -
//      delta): least squares on the samples with |rho| <= rho_linear gives the
//      slope k (1 per unit slip) and the offset delta (a wheel-radius error
//      seen as slip). With too little spread of kappa (coasting, cruising) the
//      slope is unobservable and the window reports what it saw as a bound.
//   2. The peak. A window that rises through a largest force ratio and goes
//      on to clearly more slip along which the force no longer grows (under
//      flat_share of the linear slope: a spinning or locking wheel, an ABS
//      cycle) has seen mu: the answer is that largest |F| / Fz, with the 90 %
//      interval [peak - 2 noise, peak (1 + model_error) + 2 noise]. This holds
//      on every tire family (a Magic Formula tire's force falls past its peak).
//   2b. The curvature (use_curvature, off by default). Below the peak the
//      brush curve rho = sign(s) mu (1 - (1 - theta)^3), theta = min(1,
//      k |s| / (3 mu)), s = kappa - delta, is fitted in (mu, k, delta) by a
//      log grid, golden section and Levenberg-Marquardt; a tire that used at
//      least min_utilisation of its fitted grip with sigma_mu / mu at most
//      max_relative_error would give mu +- (1.645 sigma + model_error mu).
//      On the simulator's Magic Formula tires under mild ramps it is
//      confidently wrong (dry read as 0.2-0.7), so it is off.
//   Otherwise the window gives the model-free bound max |F| / Fz of its
//   newest step (less twice the force noise), or no_data when coasting.
//   3. The slope-to-mu map (option slope_map, "k1:mu1,k2:mu2,...", slopes
//      increasing). Gustafsson found the slope itself to differ between
//      surfaces on real tires (higher on dry asphalt than on snow). Where a
//      map is given and step 2 gives only a bound, mu is the map's
//      piecewise-linear value at the linear range's slope (FitLinearSlope:
//      averaged samples, the slip noise's attenuation corrected), the
//      interval the map at k -+ 1.645 sigma_k widened by map_error; an answer
//      needs sigma_k / k <= max_slope_error, the newest step's slope to agree
//      with the rest of the window's, and (confirm) the window before to map
//      inside this one's interval. No map by default: the map is the tire's,
//      and the simulator's default tires have a slip stiffness per newton
//      that does not depend on the road (the Magic Formula's BCD = K_x), so on
//      their data the slope separates no roads; the presets mf_slip_slope and
//      tmeasy_slip_slope have one that does (docs/estimators.md, docs/tires.md).
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "estimators/sample_window.h"
#include "estimators/claim_memory.h"

namespace mubench {

struct SlipSlopeOptions {
  WindowCadence cadence;            ///< window 1000 samples, a fit every 250, at least 100 usable
  double rho_linear = 0.1;          ///< |Fx / Fz| up to which a sample counts as linear for the slope (1)
  double flat_share = 0.1;          ///< past a peak, the force's slope against the slip is under this share of the linear slope (1)
  double kappa_past = 0.02;         ///< past a peak, the slip reaches this far beyond the peak's, and half as far again as it (1)
  double k_init = 20.0;             ///< slope to start from where no linear samples show one (1 per unit slip)
  double kappa_linear = 0.01;       ///< |kappa| up to which a sample counts as linear for the starting slope (1)
  double change_ratio = 3.0;        ///< newest step's RMS error over the last fit's that means another road (1; 0: never)
  double min_kappa_spread = 0.002;  ///< least standard deviation of kappa among the linear samples for a slope (1)
  double force_sigma_n = 50.0;      ///< noise of Fx, for the model-free bound (N)
  double mu_min = 0.02;             ///< range of mu (1); an answer at either end is diverged
  double mu_max = 2.0;
  bool use_curvature = false;       ///< below a seen peak, answer from the brush curve's bend (off by default: see above)
  double min_utilisation = 0.6;     ///< use_curvature: the fitted curve must use this share of its grip on some sample (1)
  double max_relative_error = 0.05; ///< largest sigma_mu / mu for an answer (1)
  double model_error = 0.1;         ///< share of mu added to each side of the interval for the model's own error (1)
  std::string slope_map;            ///< "k1:mu1,k2:mu2,..." slopes (1 per unit slip) to mu; empty: no map
  double map_error = 0.1;           ///< added to each side of a mapped answer's interval, for the map's own error (1)
  int smooth = 10;                  ///< the slope's regression averages each sample with this many neighbours on either side
  double max_slope_error = 0.05;    ///< largest sigma_k / k of the linear slope for a mapped answer (1)
  bool confirm = true;              ///< a mapped answer only when the window before mapped to a mu inside this one's interval

  /// Claims do not outlive their evidence (estimators/claim_memory.h): this estimator reads the curve's shape far below the limit, so a tenth of mu counts as evidence.
  ClaimMemoryOptions claim{.estimate_share = 0.1};
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
  /// slope_map parsed (empty when not given); throws InputError on a bad map.
  std::vector<std::pair<double, double>> Map() const;
};

struct SlipSlopeTerm {
  double rho = 0, kappa = 0;  ///< Fx / Fz, slip ratio
  double fz = 0;              ///< N
  double f_ratio = 0;         ///< |F| / Fz, combined (the model-free bound)
};

/// The slip slope of the linear range: rho = k (kappa - delta) fitted by
/// least squares to the window's samples averaged over 2 smooth + 1
/// neighbours, those with |rho| <= rho_linear and |kappa| <= kappa_linear.
struct LinearSlope {
  bool ok = false;
  double slope = 0, offset = 0;  ///< k (1 per unit slip), delta
  double sigma = INFINITY;       ///< standard error of k (neighbours' shared noise and the residuals' correlation included)
  double spread = 0;             ///< standard deviation of the averaged kappa used
  std::size_t samples = 0;       ///< averaged samples in the linear range
};
LinearSlope FitLinearSlope(std::span<const SlipSlopeTerm> terms, const SlipSlopeOptions& o);

struct SlipSlopeFit {
  bool slope_ok = false;
  double slope = 0, offset = 0;  ///< k (1 per unit slip), delta
  std::size_t linear = 0;        ///< samples used for the slope
  bool mu_ok = false;
  double mu = 0, sigma_mu = 0, utilisation = 0, rms = 0;
  LinearSlope linear_slope;      ///< set where a map is given
  double cost = 0;               ///< 1/2 sum of squared errors of rho (1)
};

/// Whether a window went through its force peak (samples well below it in
/// slip and force, and samples well past it in slip along which the force is
/// flat against the linear slope `slope`), and the peak's force ratio.
struct PeakSeen {
  bool seen = false;
  double mu = 0, noise = 0;  ///< the largest |F| / Fz; twice its force noise over Fz
};
PeakSeen FindPeak(const std::vector<SlipSlopeTerm>& terms, const SlipSlopeOptions& o, double slope);

/// The two stages on one window (exposed for tests).
SlipSlopeFit FitSlipSlope(const std::vector<SlipSlopeTerm>& terms, const SlipSlopeOptions& o);
/// The brush curve rho(s) for slope k and mu.
double SlipCurve(double s, double k, double mu);

class SlipSlopeEstimator : public MuEstimator {
 public:
  explicit SlipSlopeEstimator(const SlipSlopeOptions& o) : o_(o), map_(o.Map()) {}
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;
  const SlipSlopeFit& last_fit() const { return last_fit_; }

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  MuEstimate FitWindow();
  bool RoadChanged();
  /// The map's piecewise-linear mu at slope k, held at its ends.
  double MapSlope(double k) const;

  SlipSlopeOptions o_;
  std::vector<std::pair<double, double>> map_;
  SampleWindow<SlipSlopeTerm> win_;
  MuEstimate last_;
  SlipSlopeFit last_fit_;
  bool previous_ok_ = false;  ///< the window before gave a mapped mu (confirm)
  double previous_mu_ = 0;
  ClaimMemory memory_{o_.claim};
};

std::unique_ptr<MuEstimator> CreateSlipSlope(const OptionMap& options);

}  // namespace mubench
