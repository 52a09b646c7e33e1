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

std::string_view ToString(ClaimCheck c) {
  switch (c) {
    case ClaimCheck::kKept: return "kept";
    case ClaimCheck::kPointBelowBound: return "point_below_bound";
    case ClaimCheck::kBelowBound: return "below_bound";
    case ClaimCheck::kTooWide: return "too_wide";
    case ClaimCheck::kUpperDropped: return "upper_dropped";
  }
  return "kept";
}

std::string_view RoadClassOf(double mu) { return kRoadClassNames[static_cast<std::size_t>(RoadClassIndex(mu))]; }

int RoadClassIndex(double mu) {
  for (int i = 0; i < kRoadClasses - 1; ++i)
    if (mu >= kRoadClassLower[static_cast<std::size_t>(i)]) return i;
  return kRoadClasses - 1;
}

int RoadStateIndex(const MuEstimate& e) {
  if (e.road_p && e.status == MuStatus::kConverged) {
    int best = 0;
    for (int i = 1; i < kRoadClasses; ++i)
      if ((*e.road_p)[static_cast<std::size_t>(i)] > (*e.road_p)[static_cast<std::size_t>(best)]) best = i;
    return best;
  }
  if (e.status == MuStatus::kConverged && e.mu && std::isfinite(*e.mu)) return RoadClassIndex(*e.mu);
  if (e.status == MuStatus::kLowerBound && e.mu_lower && std::isfinite(*e.mu_lower)) {
    const int lo = RoadClassIndex(*e.mu_lower);
    if (lo == 0) return 0;  // the bound alone reaches the dry limit
    if (e.mu_upper && std::isfinite(*e.mu_upper) && RoadClassIndex(*e.mu_upper) == lo) return lo;
  }
  return -1;
}

std::string_view RoadStateOf(const MuEstimate& e) {
  const int i = RoadStateIndex(e);
  return i < 0 ? std::string_view() : kRoadClassNames[static_cast<std::size_t>(i)];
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
