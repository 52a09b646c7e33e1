#pragma once
// Pacejka Magic Formula, the simulator's default truth.
//   F(x) = D sin(C atan(B x - E (B x - atan(B x)))),  D = mu_peak Fz,
//   B = C_alpha(Fz) / (C D) (as MF 5.2: cornering stiffness B C D does not
//   depend on mu; it depends on load, TireParams::CorneringStiffness).
// mu_peak is the road's mu times TireParams::PeakFrictionFactor (1 unless the
// peak falls with load). Shapes: C in (1, 2) (peak reached; sliding level
// sin(C pi/2) D), E < 1 (w = u - E(u - atan u) then increases with u, so the
// peak stays at D wherever E is: E near 1 bends early, E << 0 sharpens the peak).
// Lateral slip x = tan(alpha)/(1+kappa), longitudinal x = kappa/(1+kappa).
// Combined slip by normalised slip: each slip is divided by the slip of its own
// force peak, s = |(sx, sy)|, and each force is its pure curve at s times its
// share sx/s or sy/s. The resultant never exceeds D (both pure forces are at
// most D and the shares' squares add up to one).
#include "core/tire_model.h"

namespace mubench {

class MagicFormulaTire : public TireModel {
 public:
  explicit MagicFormulaTire(const TireParams& p);
  TireForces Forces(double fz_n, double kappa, double alpha_rad, double mu) const override;
  double PeakFriction(double fz_n, double mu_road) const override;
  std::string_view name() const override { return "magic_formula"; }

  /// The value u = B x at which sin(C atan(u - E(u - atan u))) peaks.
  static double PeakArgument(double c, double e);

 private:
  TireParams p_;
  double u_peak_y_;
  double u_peak_x_;
};

}  // namespace mubench
