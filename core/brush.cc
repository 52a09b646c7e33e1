#include "core/brush.h"

#include <algorithm>
#include <cmath>

namespace mubench {

namespace {

// The combined slip of the isotropic brush: the stiffness-weighted slips
// sx, sy (N), their magnitude phi and the grip limit mu Fz (peak factor).
struct Slips {
  double sx, sy, phi, limit;
};

Slips SlipsOf(const TireParams& p, double fz_n, double kappa, double tan_alpha, double mu) {
  const double c_alpha = p.CorneringStiffness(fz_n);
  const double c_kappa = p.LongitudinalStiffnessPerN(mu) * fz_n;
  const double one_k = 1.0 + std::max(kappa, -0.99);
  const double sx = c_kappa * kappa / one_k;
  const double sy = c_alpha * tan_alpha / one_k;
  return {sx, sy, std::sqrt(sx * sx + sy * sy), mu * fz_n * p.PeakFrictionFactor(fz_n)};
}

}  // namespace

TireForces BrushTire::ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return {};
  const auto [sx, sy, phi, limit] = SlipsOf(p_, fz_n, kappa, tan_alpha, mu);
  if (phi == 0.0) return {};
  const double r = p_.sliding_friction_ratio;
  double f;
  if (r == 1.0) {
    f = limit;
    if (phi < 3.0 * limit) f = phi - phi * phi / (3.0 * limit) + phi * phi * phi / (27.0 * limit * limit);
  } else {
    const double z = phi / (3.0 * limit);
    f = r * limit;
    if (z < 1.0) f = limit * (3.0 * z * (1.0 - z) * (1.0 - z) + r * z * z * (3.0 - 2.0 * z));
  }
  return {f * sx / phi, -f * sy / phi};
}

TireForces BrushTire::ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  TireForces f = ForcesTan(fz_n, kappa, tan_alpha, mu);
  if (f.fy_n == 0.0) return f;
  const Slips s = SlipsOf(p_, fz_n, kappa, tan_alpha, mu);  // the slips ForcesTan used
  const double z = s.phi / (3.0 * s.limit);
  if (!(z < 1.0)) return f;  // full sliding: a symmetric stress, no moment
  const double r = p_.sliding_friction_ratio;
  f.mz_nm = s.limit * p_.ContactHalfLength(fz_n) * z * (1.0 - z) * (1.0 - z) * (1.0 - (4.0 - 3.0 * r) * z) * (s.sy / s.phi);
  return f;
}

double BrushTire::PeakOverStatic(double r) {
  if (r >= 1.0) return 1.0;
  const double z = 1.0 / (3.0 - 2.0 * r);
  return 3.0 * z * (1.0 - z) * (1.0 - z) + r * z * z * (3.0 - 2.0 * z);
}

double BrushTire::PeakFriction(double fz_n, double mu_road) const {
  if (p_.sliding_friction_ratio == 1.0) return mu_road * p_.PeakFrictionFactor(fz_n);
  return mu_road * p_.PeakFrictionFactor(fz_n) * PeakOverStatic(p_.sliding_friction_ratio);
}

}  // namespace mubench
