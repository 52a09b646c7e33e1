#pragma once
// The results schema in one place (docs/metrics.md, "results.json"): its
// version, the keys of a job's metrics as named constants, and the one
// serialiser and the one reader of the metric structs. The leaderboard, the
// dashboard, the gate and the history read jobs through this header.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/metrics.h"

namespace mubench {

/// Schema of results.json (MAJOR.MINOR): the major changes when a reader of
/// the old one would misread the new one; files of other majors are refused.
inline constexpr const char* kResultsSchema = "mubench.results/4.4";
/// The major part of a "NAME/MAJOR.MINOR" or "MAJOR.MINOR" version ("" if none).
std::string VersionMajor(const std::string& version);

/// Keys of results.json.
namespace key {
// Top level.
inline constexpr const char* kSchema = "schema";
inline constexpr const char* kScoreVersion = "score_version";
inline constexpr const char* kSuite = "suite";
inline constexpr const char* kJobs = "jobs";
// A job's identity.
inline constexpr const char* kDataset = "dataset";
inline constexpr const char* kForce = "force";
inline constexpr const char* kEstimator = "estimator";
inline constexpr const char* kWheel = "wheel";
// The score and its parts.
inline constexpr const char* kScore = "score";
inline constexpr const char* kIntervalScore = "interval_score";
inline constexpr const char* kIsWidth = "is_width";
inline constexpr const char* kIsBelow = "is_below";
inline constexpr const char* kIsAbove = "is_above";
// Diagnostics.
inline constexpr const char* kMae = "mae";
inline constexpr const char* kRmse = "rmse";
inline constexpr const char* kConvergenceTime = "convergence_time_s";
// Claims against their evidence, over every sample, truth or not (schema 4.4).
inline constexpr const char* kClaimedShare = "claimed_share";
inline constexpr const char* kClaimPointBelow = "claim_point_below";
inline constexpr const char* kClaimBelowBound = "claim_below_bound";
inline constexpr const char* kClaimTooWide = "claim_too_wide";
inline constexpr const char* kBelowCarBound = "below_car_bound";
inline constexpr const char* kWrongClaims = "wrong_claims";
inline constexpr const char* kWrongClaimSamples = "wrong_claim_samples";
inline constexpr const char* kAvailability = "availability";
inline constexpr const char* kFailed = "failed";
inline constexpr const char* kBoundAboveTruth = "bound_above_truth";
inline constexpr const char* kPinballLower = "pinball_lower";
inline constexpr const char* kRoadClassRps = "road_class_rps";
inline constexpr const char* kCoverage = "coverage";
inline constexpr const char* kCoverageLow = "coverage_low";
inline constexpr const char* kCoverageHigh = "coverage_high";
inline constexpr const char* kWindows = "windows";
inline constexpr const char* kIntervalWidth = "interval_width";
inline constexpr const char* kForceError = "force_error_n";
inline constexpr const char* kSamples = "samples";
inline constexpr const char* kConverged = "converged";
inline constexpr const char* kConformance = "conformance";
inline constexpr const char* kRoad = "road";
inline constexpr const char* kSegments = "segments";
// A segment's own.
inline constexpr const char* kTrueMu = "true_mu";
inline constexpr const char* kFinalEstimate = "final_estimate";
inline constexpr const char* kMeanSecondHalf = "mean_second_half";
inline constexpr const char* kAbsError = "abs_error";
inline constexpr const char* kBias = "bias";
// Beside the metrics.
inline constexpr const char* kTiming = "timing";
inline constexpr const char* kSeries = "series";
inline constexpr const char* kNotRun = "not_run";
}  // namespace key

/// The number at `k` of `j`, nullopt where absent, null or not a number
/// (the one "null if absent" rule of the readers).
std::optional<double> NumberAt(const nlohmann::ordered_json& j, const char* k);
/// The string at `k` of `j`, `fallback` where absent or not a string.
std::string StringAt(const nlohmann::ordered_json& j, const char* k, const std::string& fallback = "");

/// A job's metrics as results.json stores them (the job's identity, score,
/// diagnostics, conformance, road metrics and segments).
nlohmann::ordered_json ToJson(const JobMetrics& m);
/// The metrics of a results.json job (what ToJson wrote; absent numbers stay
/// unset, so an older minor reads as far as it goes). Road metrics are not read.
JobMetrics ReadJobMetrics(const nlohmann::ordered_json& job);

}  // namespace mubench
