#include "core/tmeasy.h"

#include <algorithm>
#include <cmath>

namespace mubench {

double TmeasyTire::Evaluate(const Curve& c, double s) {
  if (s <= 0.0) return 0.0;
  if (s <= c.s_m) {
    const double sigma = s / c.s_m;
    return c.df0 * s / (1.0 + sigma * (sigma + c.df0 * c.s_m / c.f_m - 2.0));
  }
  if (s < c.s_s) {
    const double t = (s - c.s_m) / (c.s_s - c.s_m);
    return c.f_m - (c.f_m - c.f_s) * t * t * (3.0 - 2.0 * t);
  }
  return c.f_s;
}

TmeasyTire::Curve TmeasyTire::Make(double df0, double s_m, double s_s, double ratio, double f_m) const {
  // With dF0 s_M / F_M < 2 the rational part would start convex (steeper than
  // dF0 after the origin); where the parameters ask for that the peak and
  // sliding slips are stretched to keep dF0 s_M / F_M = 2.
  const double stretch = std::max(1.0, 2.0 * f_m / (df0 * s_m));
  return {df0, s_m * stretch, f_m, s_s * stretch, ratio * f_m};
}

TmeasyTire::Curve TmeasyTire::Lateral(double fz_n, double mu) const {
  const double mu_peak = mu * p_.PeakFrictionFactor(fz_n);
  return Make(p_.CorneringStiffness(fz_n), p_.tm_peak_slip_lateral * mu_peak, p_.tm_sliding_slip_lateral * mu_peak,
              p_.tm_sliding_ratio_lateral, mu_peak * fz_n);
}

TmeasyTire::Curve TmeasyTire::Longitudinal(double fz_n, double mu) const {
  const double mu_peak = mu * p_.PeakFrictionFactor(fz_n);
  return Make(p_.LongitudinalStiffnessPerN(mu) * fz_n, p_.tm_peak_slip_longitudinal * mu_peak,
              p_.tm_sliding_slip_longitudinal * mu_peak, p_.tm_sliding_ratio_longitudinal, mu_peak * fz_n);
}

TireForces TmeasyTire::ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return {};
  const Curve cx = Longitudinal(fz_n, mu), cy = Lateral(fz_n, mu);
  const double one_k = 1.0 + std::max(kappa, -0.99);
  const double sx = kappa / one_k, sy = tan_alpha / one_k;
  if (sx == 0.0 && sy == 0.0) return {};
  // Normalising factors (Rill): the peak slips' shares plus the linear slips' shares.
  const double lx = cx.f_m / cx.df0, ly = cy.f_m / cy.df0;
  const double hx = cx.s_m / (cx.s_m + cy.s_m) + lx / (lx + ly);
  const double hy = cy.s_m / (cx.s_m + cy.s_m) + ly / (lx + ly);
  const double nx = sx / hx, ny = sy / hy;
  // sqrt instead of std::hypot (several times slower): the slips, stiffnesses
  // and forces are far from overflow, and a slip too small to square is no slip.
  const double s = std::sqrt(nx * nx + ny * ny);
  if (!(s > 0.0)) return {};
  const double c = nx / s, sn = ny / s;  // direction of the normalised slip
  auto blend = [&](double x, double y) { return std::sqrt((x * c) * (x * c) + (y * sn) * (y * sn)); };
  const Curve g{blend(cx.df0 * hx, cy.df0 * hy), blend(cx.s_m / hx, cy.s_m / hy), blend(cx.f_m, cy.f_m),
                blend(cx.s_s / hx, cy.s_s / hy), blend(cx.f_s, cy.f_s)};
  const double f = Evaluate(g, s);
  return {f * c, -f * sn};
}

double TmeasyTire::TrailOverLength(double sy_abs, double sy0, double sye) {
  constexpr double kTrail0 = 1.0 / 6.0;  // (n/L)_0: n_0 = L/6 = a/3
  if (sy_abs >= sye) return 0.0;
  const double w = sy0 / sye;
  if (sy_abs <= sy0) {
    const double q = sy_abs / sy0;
    return kTrail0 * ((1.0 - w) * (1.0 - q) + w * (1.0 - (3.0 - 2.0 * q) * q * q));
  }
  const double e = (sye - sy_abs) / (sye - sy0);
  return -kTrail0 * (1.0 - w) * (sy_abs - sy0) / sy0 * e * e;
}

TireForces TmeasyTire::ForcesMomentTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  TireForces f = ForcesTan(fz_n, kappa, tan_alpha, mu);
  if (f.fy_n == 0.0) return f;
  // The combined slip as ForcesTan has it.
  const Curve cx = Longitudinal(fz_n, mu), cy = Lateral(fz_n, mu);
  const double one_k = 1.0 + std::max(kappa, -0.99);
  const double sx = kappa / one_k, sy = tan_alpha / one_k;
  const double lx = cx.f_m / cx.df0, ly = cy.f_m / cy.df0;
  const double hx = cx.s_m / (cx.s_m + cy.s_m) + lx / (lx + ly);
  const double hy = cy.s_m / (cx.s_m + cy.s_m) + ly / (lx + ly);
  const double nx = sx / hx, ny = sy / hy;
  const double s = std::sqrt(nx * nx + ny * ny);
  const double mu_peak = mu * p_.PeakFrictionFactor(fz_n);
  const double n_over_l = TrailOverLength(s * hy, p_.tm_trail_zero_slip * mu_peak, p_.tm_trail_end_slip * mu_peak);
  f.mz_nm = -f.fy_n * 2.0 * p_.ContactHalfLength(fz_n) * n_over_l;
  return f;
}

double TmeasyTire::PeakFriction(double fz_n, double mu_road) const {
  // F_M = mu_peak Fz in both directions, so every blend of them too.
  return mu_road * p_.PeakFrictionFactor(fz_n);
}

}  // namespace mubench
