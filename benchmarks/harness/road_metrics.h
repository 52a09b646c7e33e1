#pragma once
// Road state, road changes and the grip margin, scored per job
// (docs/metrics.md, "Road state and grip margin"). Not part of the composite
// score: they describe what a warning system built on the estimator would see.
//  - A true change is a sample where the truth under the wheel moves to
//    another road class. Its onset is the first sample after it whose true
//    combined utilisation exceeds 0.6 (where the new road can be seen at all);
//    a change without one before the next change is unobservable.
//  - A detection event is a sample where the estimator raises road_change, or
//    where its reported road state moves from one class to another.
//  - Detection delay: the first event after the change whose state is not
//    the old class, minus the onset (0 when it came before the onset).
//  - Hold-over: from the change, how long the estimate stays converged and
//    closer to the old road's mu than to the new one's.
//  - False changes: events more than kGraceS after the last true change (or
//    on a road that never changes), other than a change's own detection, per
//    10 minutes of such driving.
//  - Road-state accuracy: over observable samples (the score's definition)
//    whose truth is not within 0.05 of a class limit, the share whose
//    reported state is the truth's class (no state counts as wrong).
//  - Brier score of the probabilities p_dry ... p_ice over the same samples.
//  - Grip warnings (mu_used >= warn_share mu_lower): right when the truth's
//    utilisation is at least 0.8, false when it is below 0.6; over the
//    samples whose input forces give mu_used (none for vehicle-level jobs).
#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/runner.h"

namespace mubench {

struct RoadConstants {
  static constexpr double kOnset = 0.6;        ///< utilisation from which a new road counts as observable
  static constexpr double kLimitMargin = 0.05; ///< truths this close to a class limit are left out of the accuracy
  static constexpr double kGraceS = 5.0;       ///< events this soon after a true change are not false changes
  static constexpr double kLongS = 3.0;        ///< a change followed by at least this much new road is "long"
  static constexpr double kDetectGoalS = 1.0;  ///< detection goal after the onset
  static constexpr double kEstimateGoalS = 2.0;  ///< goal for an estimate within kEstimateTolerance of the new truth
  static constexpr double kEstimateTolerance = 0.05;
  static constexpr double kWarnRight = 0.8, kWarnFalse = 0.6;  ///< truth utilisation of a right / false warning
};

struct RoadMetrics {
  // Changes.
  std::size_t changes = 0;             ///< true changes of road class
  std::size_t observable_changes = 0;  ///< with an onset
  std::size_t long_changes = 0;        ///< observable, and at least kLongS of new road after the change
  std::size_t long_detected = 0;       ///< of the long ones, detected within kDetectGoalS of the onset
  std::size_t long_estimated = 0;      ///< of the long ones, converged within 0.05 of the truth within kEstimateGoalS of the onset
  std::size_t short_changes = 0, short_detected = 0;  ///< observable with less than kLongS of new road; detected before the next change
  std::optional<double> delay_s, delay_m;  ///< median detection delay over the detected observable changes
  std::optional<double> estimate_s;        ///< median time from the onset to an estimate within 0.05
  std::optional<double> holdover_s;        ///< median hold-over over all changes
  std::optional<double> holdover_max_s;
  // False changes.
  std::size_t false_changes = 0;
  double uniform_s = 0;                     ///< driving time counted for them
  std::optional<double> false_per_10min;
  // Road state.
  std::size_t state_samples = 0, state_right = 0;
  std::optional<double> state_accuracy, brier;
  // Grip margin.
  std::size_t warnings = 0, warnings_right = 0, warnings_false = 0, critical = 0, critical_warned = 0;
  std::optional<double> warn_right_share, warn_false_share, critical_warned_share;
};

RoadMetrics ScoreRoad(const JobResult& r);

nlohmann::ordered_json ToJson(const RoadMetrics& m);

}  // namespace mubench
