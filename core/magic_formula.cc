#include "core/magic_formula.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mubench {

namespace {

// sin(C atan(u - E (u - atan u))) for u >= 0.
inline double Shape(double u, double c, double e) {
  const double w = u - e * (u - std::atan(u));
  return std::sin(c * std::atan(w));
}

}  // namespace

double MagicFormulaTire::PeakArgument(double c, double e) {
  // The peak is where C atan(w) = pi/2; w(u) increases with u for E < 1.
  const double w_peak = std::tan(std::numbers::pi / (2.0 * c));
  double lo = 0.0, hi = 1.0;
  while (hi - e * (hi - std::atan(hi)) < w_peak) hi *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid - e * (mid - std::atan(mid)) < w_peak ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MagicFormulaTire::MagicFormulaTire(const TireParams& p)
    : p_(p),
      u_peak_y_(PeakArgument(p.mf_shape_lateral, p.mf_curvature_lateral)),
      u_peak_x_(PeakArgument(p.mf_shape_longitudinal, p.mf_curvature_longitudinal)) {}

TireForces MagicFormulaTire::Forces(double fz_n, double kappa, double alpha_rad, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return {};
  const double d = mu * fz_n * p_.PeakFrictionFactor(fz_n);
  const double cy = p_.mf_shape_lateral, ey = p_.mf_curvature_lateral;
  const double cx = p_.mf_shape_longitudinal, ex = p_.mf_curvature_longitudinal;
  const double by = p_.CorneringStiffness(fz_n) / (cy * d);
  const double bx = p_.longitudinal_stiffness_per_n * fz_n / (cx * d);
  const double one_k = 1.0 + std::max(kappa, -0.99);
  // Slips normalised by their peak slips (u_peak / B).
  const double nx = kappa / one_k * bx / u_peak_x_;
  const double ny = std::tan(alpha_rad) / one_k * by / u_peak_y_;
  const double s = std::sqrt(nx * nx + ny * ny);
  if (s == 0.0) return {};
  const double fx0 = d * Shape(s * u_peak_x_, cx, ex);
  const double fy0 = d * Shape(s * u_peak_y_, cy, ey);
  return {fx0 * nx / s, -fy0 * ny / s};
}

double MagicFormulaTire::PeakFriction(double fz_n, double mu_road) const {
  // Both pure curves peak at D, and the combined force is D on the normalised
  // circle s = 1, so the peak is D / Fz in every direction.
  return mu_road * p_.PeakFrictionFactor(fz_n);
}

}  // namespace mubench
