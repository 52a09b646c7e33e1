#include "core/mu_estimator.h"

#include <cmath>

namespace mubench {

std::string_view ToString(MuStatus s) {
  switch (s) {
    case MuStatus::kConverged: return "converged";
    case MuStatus::kLowerBound: return "lower_bound";
    case MuStatus::kNoData: return "no_data";
    case MuStatus::kDiverged: return "diverged";
  }
  return "diverged";
}

std::string_view RoadClassOf(double mu) {
  if (mu >= 0.75) return "dry";
  if (mu >= 0.4) return "wet";
  if (mu >= 0.12) return "snow";
  return "ice";
}

bool IsUsable(const TireSample& s, double alpha_min_rad) {
  if (!std::isfinite(s.fy_n) || !std::isfinite(s.fz_n) || !std::isfinite(s.alpha_rad) || !std::isfinite(s.c_alpha_n_per_rad))
    return false;
  if (!(s.fz_n > 0.0) || s.fz_n > 1e6) return false;
  if (!(s.c_alpha_n_per_rad > 0.0) || s.c_alpha_n_per_rad > 1e7) return false;
  const double a = std::abs(s.alpha_rad);
  if (a < alpha_min_rad || a > 1.5) return false;
  const double fy = std::abs(s.fy_n);
  return fy <= 1e6 && fy <= 5.0 * s.fz_n && std::isfinite(s.fx_n) && std::abs(s.fx_n) <= 5.0 * s.fz_n;
}

}  // namespace mubench
