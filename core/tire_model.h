#pragma once
// Tire force models used as the simulator's truth. Each is a function of the
// vertical load, the longitudinal slip ratio, the slip angle and the road's
// friction, with combined slip, and none exceeds its friction limit:
// sqrt(Fx^2 + Fy^2) <= PeakFriction(Fz, mu) Fz <= mu Fz x (load factor) for
// every input. The road's mu is the tire's peak friction unless the tire's
// peak falls with load (mu_load_sensitivity) or it slides below its static
// friction (brush with sliding_friction_ratio < 1).
#include <cmath>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mubench {

struct TireForces {
  double fx_n = 0.0;  ///< longitudinal, tire frame, positive forward (drive)
  double fy_n = 0.0;  ///< lateral, tire frame; positive slip angle gives negative force
  /// Aligning moment about the tire's vertical axis (z up, ISO 8855), N m:
  /// Mz = -t Fy with the pneumatic trail t > 0 at small slip, so a positive slip
  /// angle gives Fy < 0 and Mz > 0 (the moment turns the wheel towards its
  /// velocity). Filled by ForcesMomentTan only (0 from ForcesTan); NaN for a
  /// family without a moment (Dugoff).
  double mz_nm = 0.0;
};

struct TireParams {
  double cornering_stiffness_n_per_rad = 60000.0;  ///< C_alpha at nominal load
  double nominal_load_n = 4000.0;                  ///< Fz0: load at which C_alpha is given
  /// Truth stiffness relative to the nominal value the dataset reports (1 = as
  /// reported; 0.9 = 10 % softer, the stiffness trap of DESIGN.md).
  double stiffness_scale = 1.0;
  /// Load dependence of C_alpha: C(Fz) = C0 sin(2 atan(Fz/(p Fz0))) / sin(2 atan(1/p))
  /// (MF 5.2's Kya form); 0 keeps C_alpha constant.
  double load_sensitivity_p = 2.0;
  double longitudinal_stiffness_per_n = 16.0;  ///< C_kappa / Fz (N per unit slip, per N of load)
  /// Slip stiffness falling on slippery roads: C_kappa = longitudinal_stiffness_per_n
  /// Fz mu^q, q this exponent and mu the road's friction (so the value above is
  /// the stiffness at mu 1). The hypothesis behind slip-slope friction
  /// estimation (Gustafsson 1997; Mueller, Uchanski, Hedrick 2003): on real
  /// tires the initial slope of Fx against the slip is lower on snow than on
  /// asphalt. 0 (default): the same stiffness on every road, as MF 5.2's B C D.
  /// Longitudinal only: the cornering stiffness stays as given.
  double longitudinal_stiffness_mu_exponent = 0.0;
  double mf_shape_lateral = 1.3;               ///< Magic Formula C_y
  double mf_curvature_lateral = -0.5;          ///< Magic Formula E_y (< 1)
  double mf_shape_longitudinal = 1.65;         ///< Magic Formula C_x
  double mf_curvature_longitudinal = -0.5;     ///< Magic Formula E_x (< 1)
  /// Peak friction falling with load: mu_peak = mu_road x clamp(1 + d log2(Fz/Fz0),
  /// kMinLoadFactor, kMaxLoadFactor); d = -0.1 is -10 % per doubling of the load.
  /// 0 (default) keeps the peak at the road's mu for every load. Every family.
  double mu_load_sensitivity = 0.0;
  /// Brush: sliding over static friction (mu_sliding / mu_static, in (0, 1]); the
  /// adhesion limit uses the road's mu, the sliding zone mu x this ratio. 1 keeps
  /// one friction coefficient.
  double sliding_friction_ratio = 1.0;
  // TMeasy (Hirschberg/Rill), per direction: slip at the peak s_M and slip s_S
  // from which the force stays at the sliding level F_S, both at peak friction 1
  // (they scale with the peak friction, as Rill proposes for other roads), and
  // F_S / F_M. Slips as the Magic Formula's: kappa/(1+kappa), tan(alpha)/(1+kappa).
  // Defaults: Rill's typical passenger-car values at 4 kN (Road Vehicle Dynamics,
  // 2011: s_My 0.20, s_Sy 0.80, s_Mx 0.11, s_Sx 0.50, F_Sx/F_Mx 0.95); the lateral
  // sliding ratio is 0.95 where Rill's table has 0.99, so that the fall is visible.
  double tm_peak_slip_lateral = 0.20;           ///< s_My at peak friction 1 (tan alpha)
  double tm_sliding_slip_lateral = 0.80;        ///< s_Sy at peak friction 1 (> s_My)
  double tm_sliding_ratio_lateral = 0.95;       ///< F_Sy / F_My, in (0, 1]
  double tm_peak_slip_longitudinal = 0.11;      ///< s_Mx at peak friction 1
  double tm_sliding_slip_longitudinal = 0.50;   ///< s_Sx at peak friction 1 (> s_Mx)
  double tm_sliding_ratio_longitudinal = 0.95;  ///< F_Sx / F_Mx, in (0, 1]
  // Aligning moment (docs/tires.md). Contact half-length a(Fz) = a0 sqrt(Fz/Fz0)
  // (the contact length grows with the square root of the tire's deflection);
  // the pneumatic trail at zero slip is a/3 in every family (the brush's value
  // for a parabolic pressure).
  double contact_half_length_m = 0.075;  ///< a0: half the contact length at Fz0 (m)
  double mf_trail_shape = 1.15;           ///< Magic Formula C_t of the pneumatic trail, in (1, 2)
  double mf_trail_curvature = -0.5;       ///< Magic Formula E_t (< 1)
  /// Magic Formula: combined normalised slip (1 at the lateral force's peak) at
  /// which the pneumatic trail crosses zero; sets B_t. 1: where the brush's does.
  double mf_trail_zero_slip = 1.0;
  /// TMeasy: lateral slip s_y0 where the trail n crosses zero and s_yE where its
  /// negative part ends, both at peak friction 1 (scaled by mu_peak like s_M, s_S).
  double tm_trail_zero_slip = 0.20;
  double tm_trail_end_slip = 0.50;  ///< s_yE at peak friction 1 (> tm_trail_zero_slip)

  static constexpr double kMinLoadFactor = 0.25;  ///< floor of the load factor of the peak friction
  static constexpr double kMaxLoadFactor = 1.5;   ///< ceiling (light loads)

  /// Cornering stiffness of the truth at load fz_n (N/rad).
  double CorneringStiffness(double fz_n) const;
  /// Peak friction over the road's friction at load fz_n (exactly 1 when
  /// mu_load_sensitivity is 0).
  double PeakFrictionFactor(double fz_n) const;
  /// C_kappa / Fz on a road of friction mu_road (longitudinal_stiffness_mu_exponent).
  double LongitudinalStiffnessPerN(double mu_road) const {
    return longitudinal_stiffness_mu_exponent == 0.0 ? longitudinal_stiffness_per_n
                                                     : longitudinal_stiffness_per_n * std::pow(mu_road, longitudinal_stiffness_mu_exponent);
  }
  /// Half the contact length at load fz_n (m): a0 sqrt(Fz / Fz0).
  double ContactHalfLength(double fz_n) const;
  bool IsValid(std::string* error) const;

  /// The keys a scenario file's `tire:` map and a preset may set (name, field, meaning).
  struct Key {
    const char* name;
    double TireParams::*member;
    const char* help;
  };
  static const std::vector<Key>& Keys();
  /// Sets one key; InputError naming `where` and the valid keys for an unknown one.
  void Set(const std::string& key, double value, const std::string& where);
};

/// C(Fz) = c0 sin(2 atan(Fz / (p Fz0))) / sin(2 atan(1 / p)): the cornering
/// stiffness c0 at load Fz0, falling with load (MF 5.2's K_ya form); p <= 0:
/// c0 at every load. TireParams::CorneringStiffness and estimators that know
/// a tire's load sensitivity (trail) use it.
double LoadSensitiveStiffness(double c0, double fz_n, double p, double fz0_n);

class TireModel {
 public:
  virtual ~TireModel() = default;
  /// Forces at load fz_n (N), slip ratio kappa, slip angle alpha_rad, friction mu.
  TireForces Forces(double fz_n, double kappa, double alpha_rad, double mu) const {
    return ForcesTan(fz_n, kappa, std::tan(alpha_rad), mu);
  }
  /// The same for a slip angle given by its tangent (every family uses only
  /// tan(alpha); the simulator has it as v_lat / v_long without the angle).
  virtual TireForces ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const = 0;
  /// Forces and aligning moment (mz_nm). The forces are bit for bit those of
  /// ForcesTan; the moment costs extra, so the simulator asks for it only at the
  /// recorded samples.
  virtual TireForces ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const = 0;
  TireForces ForcesMoment(double fz_n, double kappa, double alpha_rad, double mu) const {
    return ForcesMomentTan(fz_n, kappa, std::tan(alpha_rad), mu);
  }
  /// False for a family without an aligning moment (Dugoff: mz_nm is NaN).
  virtual bool HasAligningMoment() const { return true; }
  /// The largest |F| / Fz the tire can give at load fz_n on a road of friction
  /// mu_road, over every combination of slips (the truth's mu_max at that load).
  /// Every built-in family has it in closed form.
  virtual double PeakFriction(double fz_n, double mu_road) const = 0;
  virtual std::string_view name() const = 0;
};

/// Brute-force peak of |F| / Fz over a grid of slip angles and slip ratios
/// (pure lateral, pure longitudinal and combined; for tests and for checking
/// a model's closed form). Resolution: `steps` points per slip axis.
double SearchPeakFriction(const TireModel& tire, double fz_n, double mu_road, int steps = 2000);

/// Names of the tire models (families): magic_formula, tmeasy, dugoff, brush.
const std::vector<std::pair<std::string, std::string>>& TireModelNames();
/// Creates a model by name; throws InputError on an unknown name.
std::unique_ptr<TireModel> CreateTireModel(const std::string& name, const TireParams& params);

}  // namespace mubench
