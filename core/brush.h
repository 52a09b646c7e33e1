#pragma once
// Brush (Fiala) tire model with a parabolic contact pressure and isotropic
// combined slip: with phi = |(C_kappa sx, C_alpha sy)|, the force magnitude is
// phi - phi^2/(3 mu Fz) + phi^3/(27 mu^2 Fz^2) up to full sliding at
// phi = 3 mu Fz, where it is mu Fz.
#include "core/tire_model.h"

namespace mubench {

class BrushTire : public TireModel {
 public:
  explicit BrushTire(const TireParams& p) : p_(p) {}
  TireForces Forces(double fz_n, double kappa, double alpha_rad, double mu) const override;
  std::string_view name() const override { return "brush"; }

 private:
  TireParams p_;
};

}  // namespace mubench
