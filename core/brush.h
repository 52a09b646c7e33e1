#pragma once
// Brush (Fiala) tire model with a parabolic contact pressure and isotropic
// combined slip: with phi = |(C_kappa sx, C_alpha sy)|, the force magnitude is
// phi - phi^2/(3 mu Fz) + phi^3/(27 mu^2 Fz^2) up to full sliding at
// phi = 3 mu Fz, where it is mu Fz.
// With a sliding friction below the static one (r = sliding_friction_ratio < 1)
// the adhesion zone ends where the bristle stress reaches mu_s p(x) and the
// sliding zone carries mu_k p(x) = r mu_s p(x). With z = phi / (3 mu_s Fz) and
// the adhesion zone the leading 1 - z of the contact, integrating over the
// parabolic pressure gives
//   F / (mu_s Fz) = 3 z (1 - z)^2 + r z^2 (3 - 2 z)   (z < 1),  r (z >= 1).
// dF/dz = 3 (1 - z)(1 - (3 - 2r) z): the peak is at z* = 1 / (3 - 2r) with
// F*/(mu_s Fz) = 3 z* (1 - z*)^2 + r z*^2 (3 - 2 z*), above the sliding level
// r and below 1 (r = 0.8: z* = 0.714, peak 0.816). r = 1 is the formula above.
// mu_s is the road's mu times TireParams::PeakFrictionFactor.
// Aligning moment: the moment of the same stress distribution about the
// contact centre, a = TireParams::ContactHalfLength (derivation in docs/tires.md),
//   Mz = mu_s Fz a z (1 - z)^2 (1 - (4 - 3r) z) sy/phi   (z < 1),  0 (z >= 1);
// r = 1: Fiala's mu Fz a z (1 - z)^3, trail a (1 - z)^3 / (3 - 3z + z^2),
// a/3 at zero slip, zero at full sliding, the moment largest at z = 1/4.
// The moment of Fx about the contact centre (from the lateral bristle
// deflection) is not modelled (rigid carcass, no lateral offset of Fx).
#include "core/tire_model.h"

namespace mubench {

class BrushTire : public TireModel {
 public:
  explicit BrushTire(const TireParams& p) : p_(p) {}
  TireForces ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  TireForces ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const override;
  double PeakFriction(double fz_n, double mu_road) const override;
  std::string_view name() const override { return "brush"; }
  /// Peak of F / (mu_s Fz) for a sliding/static ratio r (1 at r = 1).
  static double PeakOverStatic(double r);

 private:
  TireParams p_;
};

}  // namespace mubench
