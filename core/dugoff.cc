#include "core/dugoff.h"

#include <algorithm>
#include <cmath>

namespace mubench {

double DugoffLateralForce(double c_alpha, double tan_alpha, double fz_n, double mu) {
  const double demand = 2.0 * c_alpha * std::abs(tan_alpha);
  const double linear = -c_alpha * tan_alpha;
  if (demand <= mu * fz_n) return linear;  // lambda >= 1 (also tan_alpha == 0)
  const double lambda = mu * fz_n / demand;
  return linear * (2.0 - lambda) * lambda;
}

TireForces DugoffTire::ForcesTan(double fz_n, double kappa, double tan_alpha, double mu) const {
  if (!(fz_n > 0.0) || !(mu > 0.0)) return {};
  const double c_alpha = p_.CorneringStiffness(fz_n);
  const double c_kappa = p_.LongitudinalStiffnessPerN(mu) * fz_n;
  const double one_k = 1.0 + std::max(kappa, -0.99);
  const double sx = c_kappa * kappa / one_k;
  const double sy = c_alpha * tan_alpha / one_k;
  const double demand = 2.0 * std::sqrt(sx * sx + sy * sy);
  const double limit = mu * fz_n * p_.PeakFrictionFactor(fz_n);
  double f = 1.0;
  if (demand > limit) {
    const double lambda = limit / demand;
    f = (2.0 - lambda) * lambda;
  }
  return {sx * f, -sy * f};
}

}  // namespace mubench
