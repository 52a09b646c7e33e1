#pragma once
// TMeasy tire (Hirschberg, Rill): per direction a characteristic given by the
// initial slope dF0 (the stiffness), the peak F_M at slip s_M, and the sliding
// force F_S reached at s_S; between them (sigma = s / s_M)
//   s <= s_M:        F = dF0 s / (1 + sigma (sigma + dF0 s_M / F_M - 2))
//   s_M < s <= s_S:  F = F_M - (F_M - F_S) t^2 (3 - 2 t),  t = (s - s_M) / (s_S - s_M)
//   s > s_S:         F = F_S
// The rational part peaks at sigma = 1 with F = F_M for any dF0 s_M / F_M > 0;
// the cubic leaves F_M and meets F_S with zero slope, so F <= F_M everywhere.
// Here F_M = mu_peak Fz in both directions (mu_peak: the road's mu times the
// load factor of TireParams::PeakFrictionFactor), dF0 = C_alpha(Fz) laterally
// and C_kappa = longitudinal_stiffness_per_n Fz mu^q longitudinally (q the exponent, TireParams), s_M and s_S the
// parameters times mu_peak (Rill's scaling for other road frictions: the peak
// slip shrinks with the friction at unchanged stiffness).
// Slips: sx = kappa/(1+kappa), sy = tan(alpha)/(1+kappa). Combined slip by
// TMeasy's normalised slip: sx/sx_hat, sy/sy_hat with
//   sx_hat = s_Mx/(s_Mx + s_My) + (F_Mx/dF0x) / (F_Mx/dF0x + F_My/dF0y), sy_hat alike,
// s = |(sx/sx_hat, sy/sy_hat)|, cos phi and sin phi its direction, and the
// generalised characteristic's dF0, s_M, F_M, s_S, F_S the ellipse blends of
// both directions' (e.g. F_M = |(F_Mx cos phi, F_My sin phi)|); the force
// F(s) is split as (cos phi, sin phi). |F| <= F_M(phi) = mu_peak Fz.
// Aligning moment (Rill): Mz = -n Fy with the pneumatic trail n over the contact
// length L = 2a (TireParams::ContactHalfLength) a function of the lateral slip,
// w = s_y0 / s_yE, q = |sy| / s_y0:
//   |sy| <= s_y0:          n/L = (n/L)_0 [(1 - w)(1 - q) + w (1 - (3 - 2q) q^2)]
//   s_y0 < |sy| <= s_yE:   n/L = -(n/L)_0 (1 - w) (|sy| - s_y0)/s_y0 ((s_yE - |sy|)/(s_yE - s_y0))^2
//   |sy| > s_yE:           n/L = 0
// (n/L)_0 = 1/6 (n_0 = a/3, as the other families), s_y0 and s_yE the
// parameters times mu_peak. Combined slip: |sy| is replaced by the combined
// normalised slip times the lateral normalising factor (s hy: |sy| in pure
// lateral slip, larger with a longitudinal slip), so the trail falls with it.
#include "core/tire_model.h"

namespace mubench {

class TmeasyTire : public TireModel {
 public:
  explicit TmeasyTire(const TireParams& p) : p_(p) {}
  TireForces ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  TireForces ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  /// n / L at lateral slip sy_abs >= 0 for the trail's slips sy0 < sye.
  static double TrailOverLength(double sy_abs, double sy0, double sye);
  double PeakFriction(double fz_n, double mu_road) const override;
  std::string_view name() const override { return "tmeasy"; }

  /// One direction's characteristic: the parameters of the curve F(s).
  struct Curve {
    double df0;  ///< initial slope (N per unit slip)
    double s_m;  ///< slip at the peak
    double f_m;  ///< peak force (N)
    double s_s;  ///< slip where sliding starts
    double f_s;  ///< sliding force (N)
  };
  /// F(s) for s >= 0.
  static double Evaluate(const Curve& c, double s);
  /// The lateral and longitudinal curves at load fz_n on a road of friction mu.
  Curve Lateral(double fz_n, double mu) const;
  Curve Longitudinal(double fz_n, double mu) const;

 private:
  Curve Make(double df0, double s_m, double s_s, double ratio, double f_m) const;
  TireParams p_;
};

}  // namespace mubench
