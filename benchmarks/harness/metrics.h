#pragma once
// Scoring (docs/metrics.md, score version kScoreVersion). One proper scoring
// rule over every sample with a known truth: each answer is a predictive
// interval [l, u] inside the friction range [0, 2] (core/friction_range.h),
//   converged     [mu_lower, mu_upper] (nominal 90 %), or [mu, mu] without one;
//   lower_bound   [mu_lower, mu_upper] where it gives an upper end, else [mu_lower, 2];
//   no_data, diverged   the prior [0, 2];
// scored by the interval score of Gneiting and Raftery (2007), uncapped,
//   IS(l, u; y) = (u - l) + (2 / 0.1) (l - y)+ + (2 / 0.1) (y - u)+,
// each sample weighted by its duration (half the gap to each neighbour, at
// most 1 s of each). A
// job's score is the skill over the prior: 100 (1 - sum w IS / sum w IS_prior);
// negative where an estimator does worse than knowing nothing. No weight
// depends on the truth, its utilisation or where in a drive a sample lies.
// Diagnostics beside it (never inside): MAE of converged points, coverage of
// the converged intervals, the share of time the interval's lower end lies
// above the truth, the pinball loss of that lower end at tau = 0.05, the
// ranked probability score of the road class, and the road-change metrics.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/harness/road_metrics.h"
#include "benchmarks/harness/runner.h"

namespace mubench {

/// Version of the score's definition (MAJOR.MINOR): the major changes when a
/// score means something else; the gate compares only equal majors.
inline constexpr const char* kScoreVersion = "3.0";

/// Constants of the score (docs/metrics.md).
struct ScoreConstants {
  static constexpr double kAlpha = 0.1;          ///< the intervals are nominal 1 - kAlpha = 90 %
  static constexpr double kPinballTau = 0.05;    ///< the quantile a lower end stands for
  static constexpr std::size_t kWindow = 2000;   ///< samples per coverage window (and the utilisation window)
  static constexpr double kObservable = 0.6;     ///< conformance only: peak utilisation below which a number is a guess
  static constexpr double kMaxHalfGapS = 1.0;    ///< most of a gap to a neighbour a sample's duration takes (s): a longer gap is a pause
};

/// A sample's answer as the predictive interval the score judges.
struct PredictiveInterval {
  double lower = 0, upper = 0;
};
/// The interval of an answer (see the header comment), clipped to [0, 2];
/// a non-finite mu_lower or mu_upper counts as absent.
PredictiveInterval IntervalOf(MuStatus status, const std::optional<double>& mu, const std::optional<double>& mu_lower,
                              const std::optional<double>& mu_upper);
PredictiveInterval IntervalOf(const SampleRecord& x);

/// The interval score (Gneiting, Raftery 2007) of [lower, upper] for the truth.
double IntervalScore(double lower, double upper, double truth, double alpha = ScoreConstants::kAlpha);
/// Its parts: the width, the miss below (the truth below the interval: a
/// claim above the real friction) and the miss above, each as it enters IS.
struct IntervalScoreParts {
  double width = 0, below = 0, above = 0;
  double total() const { return width + below + above; }
};
IntervalScoreParts IntervalScoreOf(double lower, double upper, double truth, double alpha = ScoreConstants::kAlpha);

/// Duration of each sample: half the gap to each neighbour, at most
/// kMaxHalfGapS of each (a single sample: 1).
std::vector<double> SampleDurations(const std::vector<SampleRecord>& samples);

/// Pinball (quantile) loss of a claimed tau-quantile q for the truth y.
double PinballLoss(double q, double y, double tau = ScoreConstants::kPinballTau);

/// Road-class probabilities (core/mu_estimator.h order: dry, wet, snow, ice)
/// of an interval taken as uniform over [l, u] (a point: its own class).
std::array<double, kRoadClasses> ClassProbabilities(double lower, double upper);
/// Ranked probability score of road-class probabilities (dry, wet, snow,
/// ice) for the truth's class, over the classes in friction order and
/// divided by the 3 steps between them: 0 for certainty in the right class,
/// 1 for certainty in the class farthest from it.
double RankedProbabilityScore(const std::array<double, kRoadClasses>& p, int true_class);

/// Sums over one group of samples (a segment, or a whole job); the weighted
/// sums carry the samples' durations.
struct ScoreTally {
  std::size_t samples = 0, converged = 0;
  double weight = 0, weight_converged = 0, weight_failed = 0;
  double is_sum = 0, prior_sum = 0, width_sum = 0, below_sum = 0, above_sum = 0;
  double above_truth = 0, pinball_sum = 0, rps_sum = 0;
  double err_abs = 0, err_sq = 0, err_sum = 0, conv_width_sum = 0;  ///< over converged samples (counts, not durations)
  std::size_t windows = 0, covered = 0;                             ///< coverage, one count per window
  double force_error = 0;
  std::size_t force_errors = 0;
  // Conformance (docs/estimators.md, cross-tire table): answers where the
  // window's peak utilisation stayed below 0.6, and where it passed 0.9 for at
  // least a fifth of the window.
  std::size_t low_answers = 0, low_wrong = 0, low_uncovered = 0, near_answers = 0;
  double near_err = 0;
  void Add(const ScoreTally& o);
};

/// What the score and its diagnostics say about one group of samples.
struct ScoreSummary {
  double score = 0;                           ///< skill over the prior, 100 (1 - sum w IS / sum w IS_prior); NaN: nothing scored
  std::optional<double> interval_score;       ///< duration-weighted mean IS
  std::optional<double> is_width, is_below, is_above;  ///< its parts (they add up to it)
  double availability = 0;                    ///< share of the time with a converged estimate
  double failed = 0;                          ///< share of the time `no_data` or `diverged`
  std::optional<double> bound_above_truth;    ///< share of the time the interval's lower end is above the truth
  std::optional<double> pinball_lower;        ///< mean pinball loss of the lower end at tau = 0.05
  std::optional<double> road_class_rps;       ///< mean ranked probability score of the road class
  std::optional<double> coverage;             ///< share of windows whose converged interval holds the truth
  std::optional<double> interval_width;       ///< mean width of the converged answers' intervals
  std::optional<double> force_error_n;        ///< mean |dF| of the fits
  std::size_t samples = 0, converged = 0, windows = 0;
};

struct SegmentMetrics : ScoreSummary {
  std::string road;
  double true_mu = 0;
  std::optional<double> final_estimate, mean_second_half, abs_error, rmse, bias, convergence_time_s;
};

/// Conformance of the answers by excitation (docs/estimators.md).
struct Conformance {
  std::size_t low_answers = 0;    ///< converged samples whose window peaked below 0.6 utilisation
  std::size_t low_wrong = 0;      ///< of those, more than 0.15 off
  std::size_t low_uncovered = 0;  ///< of those, the truth outside the interval
  std::size_t near_answers = 0;   ///< converged samples whose window was above 0.9 for >= 20 % of it
  std::optional<double> near_mae; ///< their mean |error|
};

/// A converged mu farther than this from the truth is a wrong claim (1): the
/// width of the narrowest road class (snow: 0.12-0.4) halved, about.
inline constexpr double kWrongClaimError = 0.15;

struct JobMetrics : ScoreSummary {
  std::string dataset, force, estimator, wheel;
  std::vector<SegmentMetrics> segments;
  std::optional<double> mae, rmse, convergence_time_s;  ///< of the converged points
  std::optional<double> coverage_low, coverage_high;    ///< coverage's 95 % Wilson interval
  /// Over every sample, with or without a truth (duration-weighted shares):
  /// converged; changed by the claim guard (estimators/claim_guard.h) by
  /// raising the interval to its bound, replacing it with the bound, or
  /// taking the point from an interval wider than kMaxConvergedWidth; and
  /// the claim lying wholly below the car's bound |a| / g - kCarBoundMargin
  /// (over the samples with ax and ay). Empty for a job without samples.
  std::optional<double> claimed_share, claim_point_below, claim_below_bound, claim_too_wide, below_car_bound;
  /// A confident wrong road: the share of the time with a truth that is
  /// converged more than kWrongClaimError off it, and the count of such samples.
  std::optional<double> wrong_claims;
  std::size_t wrong_claim_samples = 0;
  Conformance conformance;
  RoadMetrics road;  ///< road state, road changes, grip margin (diagnostics)
};

/// Road class of a friction value: dry >= 0.75 > wet >= 0.4 > snow >= 0.12 > ice.
std::string RoadClass(double mu);

/// Wilson score interval of a binomial share k / n at normal quantile z.
std::pair<double, double> WilsonInterval(std::size_t k, std::size_t n, double z = 1.96);

JobMetrics Score(const JobResult& r);

}  // namespace mubench
