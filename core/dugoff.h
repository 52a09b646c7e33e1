#pragma once
// Dugoff tire model (seed paper eq. 2-4) and its combined-slip form.
//   Fy = -C_alpha tan(alpha) f(lambda),  lambda = mu Fz / (2 C_alpha |tan alpha|),
//   f = (2 - lambda) lambda if lambda < 1, else 1.
// Below half the friction limit (lambda >= 1) the force does not depend on mu.
// The truth model's mu is the road's times TireParams::PeakFrictionFactor.
// Dugoff has no aligning moment: ForcesMomentTan gives mz_nm = NaN, and the
// simulator writes no mz_*, true_mz_* or steer_torque columns for it.
#include <limits>

#include "core/tire_model.h"

namespace mubench {

/// Pure lateral Dugoff force (N) for per-tire stiffness c_alpha (N/rad).
double DugoffLateralForce(double c_alpha_n_per_rad, double tan_alpha, double fz_n, double mu);

class DugoffTire : public TireModel {
 public:
  explicit DugoffTire(const TireParams& p) : p_(p) {}
  TireForces ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  TireForces ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const override {
    TireForces f = ForcesTan(fz_n, kappa, tan_alpha, mu);
    f.mz_nm = std::numeric_limits<double>::quiet_NaN();
    return f;
  }
  bool HasAligningMoment() const override { return false; }
  /// The force tends to mu_peak Fz at large slip: the supremum.
  double PeakFriction(double fz_n, double mu_road) const override { return mu_road * p_.PeakFrictionFactor(fz_n); }
  std::string_view name() const override { return "dugoff"; }

 private:
  TireParams p_;
};

}  // namespace mubench
