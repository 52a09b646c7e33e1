#pragma once
// How well an observer's output matches a dataset's truth (docs/observers.md,
// "Scoring an observer"): sideslip, axle and per-tire lateral forces with the
// left/right split apart, loads, consistency (NEES of [vx, vy, r]), and what
// happens after speed jumps. Needs the true_* columns; those it lacks leave the
// metrics that need them NaN.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset.h"
#include "core/observer.h"

namespace mubench {

struct BetaBand {
  std::size_t samples = 0;
  double rmse_deg = kNaN;
};

struct ObserverAccuracy {
  std::size_t samples = 0;
  double beta_rmse_deg = kNaN;
  /// beta RMSE by the largest friction utilisation over the four tires,
  /// sqrt(Fx^2 + Fy^2) / (mu Fz): below 0.5, 0.5-0.9, above 0.9.
  BetaBand linear, nonlinear, limit;
  double beta_max_drift_deg = kNaN;   ///< largest |mean beta error| over any 10 s (drift)
  double axle_fy_rmse_pct = kNaN;     ///< worst axle, % of that axle's peak |Fy|
  double split_rmse_pct = kNaN;       ///< worst tire, error of the left/right share x true axle force, % of the tire's peak
  double tire_fy_rmse_pct = kNaN;     ///< worst tire, % of its peak |Fy|
  double fz_rmse_pct = kNaN;          ///< worst tire, % of its static load
  double nees_inside_pct = kNaN;      ///< share of steps whose NEES of [vx, vy, r] is inside the chi-square 95 % band
  double nees_below_pct = kNaN, nees_above_pct = kNaN;
  std::size_t reinitialisations = 0;
  std::size_t speed_jumps = 0;        ///< true |dvx| > 1 m/s between two samples
  double worst_recovery_s = kNaN;     ///< after a jump, time until |beta error| stays below 0.5 deg (NaN: no jump)
};

/// Scores `states` (one per dataset row) against the truth. The first
/// `settle_s` seconds after the start are left out (the filters' start-up).
ObserverAccuracy ScoreObserver(const Dataset& ds, const std::vector<TireStates>& states, double settle_s = 0.5);

nlohmann::ordered_json ToJson(const ObserverAccuracy& a);

}  // namespace mubench
