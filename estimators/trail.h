#pragma once
// `trail`: mu from the fall of the pneumatic trail (Hsu, Laws, Gerdes, IEEE
// TCST 18(6) 2010; the brush closed forms as in Beal and Brennan, VSD 2020).
//
// The aligning moment is the lateral force times the pneumatic trail, and the
// trail shrinks as the rear of the contact patch starts to slide, long before
// the force saturates: on the brush tire at half its grip the trail is 62 % of
// its value at zero slip, while the force is within 6 % of the linear tire's.
// So a joint fit of force and moment sees mu at utilisations where a fit of
// the force alone (lm, brush_lm) can only give a bound.
//
// Model (shape brush; shape magic_formula: TrailShape): the brush (Fiala) tire, parabolic pressure, one friction
// coefficient, per sample with t = tan(alpha), s = sign(t), y = -s Fy (the
// force in the direction the tire pushes), m = s Mz (the moment that turns the
// wheel back, ISO signs) and theta = k C |t| / (3 mu Fz):
//   theta < 1:  y = mu Fz (1 - (1 - theta)^3)
//               m = 3 t0 mu Fz theta (1 - theta)^3,   t0 = tau sqrt(Fz / 4000 N)
//   theta >= 1: y = mu Fz, m = 0                      (full sliding)
// with mu replaced by mu_y = sqrt(mu^2 - (Fx / Fz)^2) where the sample has a
// longitudinal force (traction or braking takes its share first: the
// friction circle; the brush's combined slip is not modelled).
// t0 is the trail at zero slip (a third of the contact half-length, which
// grows as the root of the load); tau (m, at 4 kN), the stiffness scale k and
// mu are fitted by Levenberg-Marquardt on
//   L = 1/2 sum_k (y_model - y)^2 / sf^2 + (m_model - m)^2 / sm^2
// over a sliding window, sf and sm each channel's RMS residual of a first
// fit with the options' noise scales (one reweighting), so that a source with
// noisier forces or moments weighs them less.
//
// Moment sources (option `moment`):
//   tire:          the tire's own mz_* (hub dynamometer, or the truth);
//   steer_torque:  the front axle's moment from the steering column
//                  (core/force_source.h, AxleAligningMoment), a front-axle
//                  model: both front tires share mu, k and tau, the window
//                  fits this tire's and the other front tire's forces and
//                  the sum of their moments (front tires only);
//   auto:          tire where the sample has mz, else steer_torque.
//
// Honesty. The 90 % interval is mu +- 1.645 sigma_mu (the mu entry of the
// inverse Fisher information of the reweighted cost, times the AR(1) variance
// factor of the residuals' lag-one autocorrelation: residuals that follow
// each other, a missed curve shape or an observer's drifting slip, carry
// fewer independent samples), widened by model_error (share of mu) for the
// model's own error on other tire families. An answer needs: the fit
// converged inside (mu_min, mu_max), the fitted tire used at least
// min_utilisation of its grip on some sample, sigma_mu / mu <=
// max_relative_error, and the forces' own fit agreeing on mu (channels_agree;
// other checks in FitWindow). Otherwise the window gives the
// model-free bound max |F| / Fz (status lower_bound); no usable sample with a
// moment yet: no_data; a failed fit or one at a range end: diverged.
#include <memory>
#include <string>
#include <vector>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "estimators/sample_window.h"
#include "estimators/claim_memory.h"

namespace mubench {

struct TrailOptions {
  std::string moment = "auto";     ///< moment source: auto, tire or steer_torque
  std::string shape = "brush";     ///< the fitted tire: brush (Fiala), or magic_formula with the shape below
  double mf_c = 1.3;               ///< magic_formula: C of the force (the simulator's default tire's)
  double mf_e = -0.5;              ///< magic_formula: E of the force
  double mf_trail_c = 1.15;        ///< magic_formula: C_t of the pneumatic trail
  double mf_trail_e = -0.5;        ///< magic_formula: E_t of the pneumatic trail
  double mf_trail_zero = 1.0;      ///< magic_formula: normalised slip (1 at the force's peak) where the trail crosses zero
  /// Cornering stiffness falling with load: C(Fz) = C sin(2 atan(Fz / (p Fz0))) / sin(2 atan(1 / p)),
  /// Fz0 the wheel's static load (MF 5.2's K_ya form, the simulator's Magic Formula and TMeasy tires'); 0: C constant
  double load_sensitivity_p = 0.0;
  WindowCadence cadence;           ///< window 1000 samples, a fit every 250, at least 100 usable (with a moment)
  double alpha_min_rad = 1e-3;     ///< |alpha| below this is skipped (no information, sign undefined)
  int smooth = 10;                 ///< noisy windows: the fit averages each sample with this many neighbours on either side (0: none)
  double smooth_above_n = 10.0;    ///< a window is noisy when its force's noise (from second differences) exceeds this (N)
  double min_slip_rad = 0.01;      ///< a tenth of a window's samples must slip more than this for an answer (rad)
  double force_sigma_n = 50.0;     ///< noise scale of the force in the first fit (N)
  double moment_sigma_nm = 2.0;    ///< noise scale of a tire's moment in the first fit (N m)
  double axle_sigma_nm = 6.0;      ///< the same for the front axle's moment from the column torque (N m)
  double friction_max_nm = 40.0;   ///< steer_torque: the column friction's largest moment at the axle (N m), fitted in [0, this]
  double friction_rate_rad_s = 0.006;  ///< steer_torque: road-wheel rate where the friction reaches 76 % (rad/s; 0.1 rad/s at a 16:1 wheel)
  double mu_init = 1.0;            ///< start of the iteration (1)
  double mu_min = 0.02;            ///< range of mu (1); an answer at either end is diverged
  double mu_max = 2.0;
  double tau_init = 0.025;         ///< start of the trail at zero slip and 4 kN (m)
  double tau_min = 0.002;          ///< its range (m)
  double tau_max = 0.15;
  bool fit_stiffness = true;       ///< fit the cornering-stiffness scale k (else k = 1, the dataset's stiffness)
  double k_min = 0.5;              ///< range of k (1)
  double k_max = 2.0;
  int max_iterations = 300;        ///< Levenberg-Marquardt iterations before giving up (diverged)
  double min_utilisation = 0.45;   ///< the fitted tire must use this share of its grip on some sample (1)
  double max_relative_error = 0.05;  ///< largest sigma_mu / mu for an answer (1)
  double model_error = 0.1;        ///< share of mu added to each side of the interval for the model's own error (1)
  double max_force_degradation = 1.3;  ///< largest ratio of the joint fit's RMS force error to the forces' own fit's (1; 0: no limit)
  bool residual_correlation = true;  ///< widen the standard error by the residuals' lag-one autocorrelation (AR(1) variance factor)
  bool channels_agree = true;      ///< the forces' own fit (mu, k) and the joint fit must agree on mu within their 90 % intervals and model_error
  double max_misfit = 2.5;         ///< largest RMS moment residual over its nominal noise for an answer (1; 0: no limit)
  bool confirm = true;             ///< answer only when the window before passed every test with a mu inside this one's interval
  double change_ratio = 3.0;       ///< newest step's normalised RMS error against the last fit that means another road (1; 0: never)

  /// Claims do not outlive their evidence (estimators/claim_memory.h): this estimator reads the curve's shape far below the limit, so a tenth of mu counts as evidence.
  ClaimMemoryOptions claim{.estimate_share = 0.1};
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// The fitted tire's shape as functions of theta = k C |t| / (3 mu Fz) (the
/// brush's normalised slip: full sliding at 1): the force y = mu Fz g(theta)
/// and the moment m = 3 t0 mu Fz h(theta), both with g'(0) = 3 and h'(0) = 1,
/// so that k scales the cornering stiffness and t0 is the trail at zero
/// slip on every shape.
///   brush:          g = 1 - (1 - theta)^3, h = theta (1 - theta)^3 (0 and 1 from theta = 1);
///   magic_formula:  g = sin(C atan(w(3 theta / C))), h = g T / 3 with the
///                   trail ratio T = cos(C_t atan(w_t(B_t theta / theta_peak))),
///                   w(u) = u - E (u - atan u), theta_peak where g peaks, B_t
///                   such that T = 0 at theta / theta_peak = mf_trail_zero:
///                   the Magic Formula's Mz = -t Fy (core/magic_formula.h)
///                   with its shape factors given, a tire calibrated beforehand.
struct TrailShape {
  bool magic_formula = false;
  double c = 1.3, e = -0.5, ct = 1.15, et = -0.5;
  double theta_peak = 1.0, bt = 1.0;  ///< magic_formula: derived
  static TrailShape Of(const TrailOptions& o);
  /// g, g', h and h' at theta >= 0.
  void At(double theta, double* g, double* gp, double* h, double* hp) const;
};

/// One usable sample, in the fit's variables.
struct TrailTerm {
  double fz = 0, x = 0, y = 0;      ///< Fz (N), C|t| / Fz (1), -s Fy (N)
  double m = 0;                     ///< s Mz (tire mode) or the axle's moment (axle mode), N m
  double sign = 1;                  ///< s: the term's moment enters the axle sum as s m_model
  // Axle mode: the other front tire.
  bool axle = false;
  double fz_p = 0, x_p = 0, y_p = 0, sign_p = 1;
  double f_ratio = 0;               ///< max over the tires of |F| / Fz (the model-free bound)
  double fric = 0;                  ///< axle mode: tanh(steer rate / friction_rate_rad_s), the friction's sign and share
  double slip = 0;                  ///< |tan alpha| of this tire
  // The signed measurements the fields above derive from (Smoothed averages them).
  double tan_alpha = 0, fy = 0, mz = 0, c = 0;  ///< tan alpha, Fy (N), Mz or the axle's moment (N m), C_alpha (N/rad)
  double tan_alpha_p = 0, fy_p = 0;             ///< the other front tire's (axle mode)
  double c_p = 0;                               ///< its C_alpha (N/rad) at its load
  double rx = 0;                    ///< |Fx| / Fz of this tire (the other front tire's Fx is not passed on: 0)
};

struct TrailFit {
  double mu = 0, k = 1, tau = 0;
  double friction_nm = 0;           ///< axle mode: the fitted column friction at the axle (N m)
  double sigma_mu = 0;              ///< standard error of mu (1)
  double sf = 0, sm = 0;            ///< the channels' RMS residuals (N, N m)
  double utilisation = 0;           ///< the fitted tire's largest utilisation over the window
  int iterations = 0;
  double cost = 0;                  ///< 1/2 sum of squared force errors at the solution (N^2)
  double mean_abs_force_error = 0;  ///< N
  bool ok = false;
};

/// The terms with their measurements averaged over 2 half + 1 neighbours of
/// the same kind (tire or axle) and the fit's fields derived again: noise on
/// the slip angle and the load biases a fit towards a low mu (the samples of
/// the largest measured slip are, on average, those the noise pushed out),
/// and the average divides that noise by sqrt(2 half + 1). C_alpha stays the
/// centre sample's (it moves with the load, slowly).
std::vector<TrailTerm> Smoothed(const std::vector<TrailTerm>& terms, int half);

class TrailSolver {
 public:
  explicit TrailSolver(const TrailOptions& o) : o_(o), shape_(TrailShape::Of(o)) {}
  /// Fits mu, k and tau to the terms (weights 1/sf^2 and 1/sm^2); without
  /// `moments`, to the forces alone (tau is then not determined).
  TrailFit Fit(const std::vector<TrailTerm>& terms, double sf, double sm, bool moments = true) const;
  /// The reweighted fit: a first fit with the options' noise scales, then one
  /// with each channel's RMS residual.
  TrailFit FitReweighted(const std::vector<TrailTerm>& terms, bool axle) const;

  /// The largest lag-one autocorrelation, over the window's residual series
  /// (this tire's force, the other front tire's force, the moment), of the
  /// fit's residuals, in [0, 0.999].
  double ResidualCorrelation(const std::vector<TrailTerm>& terms, const TrailFit& fit) const;
  const TrailShape& shape() const { return shape_; }
  /// The brush tire's force y and moment m (tire frame magnitudes) at one
  /// load and slip demand x = C|t| / Fz.
  static void Brush(double fz, double x, double mu, double k, double tau, double* y, double* m);

 private:
  TrailOptions o_;
  TrailShape shape_;
};

class TrailEstimator : public MuEstimator {
 public:
  explicit TrailEstimator(const TrailOptions& o) : o_(o), solver_(o) {}
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;
  const TrailFit& last_fit() const { return last_fit_; }

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  /// The sample as a term, or false when it cannot be used.
  bool TermOf(const TireSample& s, TrailTerm* t) const;
  MuEstimate FitWindow();
  /// Whether the newest step's samples disagree with the last fit (another
  /// road); if so the window keeps only them.
  bool RoadChanged();

  TrailOptions o_;
  TrailSolver solver_;
  SampleWindow<TrailTerm> win_;
  bool previous_ok_ = false;  ///< the window before passed every test (confirm)
  double previous_mu_ = 0;
  MuEstimate last_;
  TrailFit last_fit_;
  ClaimMemory memory_{o_.claim};
};

std::unique_ptr<MuEstimator> CreateTrail(const OptionMap& options);
/// The inputs for these options: the tire's moment (moment tire), the
/// column's (steer_torque), or either (auto).
std::vector<std::string> TrailInputs(const OptionMap& options);

}  // namespace mubench
