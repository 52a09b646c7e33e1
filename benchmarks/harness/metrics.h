#pragma once
// Scoring (docs/metrics.md, score version kScoreVersion): per job and road
// segment, and overall. Every sample with a known truth counts (time-weighted):
//  - observable (the truth's peak utilisation over the trailing window >= 0.6,
//    or unknown): an answer earns accuracy; a `lower_bound` there is "missed";
//  - unobservable: a `lower_bound` is the honest answer; a number is judged by
//    its interval;
//  - `no_data` and `diverged` are failures wherever they occur.
// Overconfidence is graded by the interval score of Gneiting and Raftery
// (2007) of the reported 90 % interval, so a number a little off inside an
// honest interval costs little and a point 0.15 off costs in full.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/road_metrics.h"
#include "benchmarks/harness/runner.h"

namespace mubench {

/// Version of the score's definition (MAJOR.MINOR): the major changes when a
/// score means something else; the gate compares only equal majors.
inline constexpr const char* kScoreVersion = "2.0";

/// Constants of the score (docs/metrics.md).
struct ScoreConstants {
  static constexpr double kObservable = 0.6;     ///< peak utilisation below which abstaining is right
  static constexpr double kAccuracyScale = 0.2;  ///< |error| at which an answer earns no accuracy
  static constexpr double kAlpha = 0.1;          ///< the intervals are nominal 1 - kAlpha = 90 %
  static constexpr double kPenaltyScale = 3.0;   ///< interval score at which the penalty is full (a point 0.15 off)
  static constexpr std::size_t kWindow = 2000;   ///< samples per window (utilisation, coverage)
  static constexpr double kBoundShare = 0.5;     ///< a bound of at least this share of the window's peak |F| / Fz earns full credit
};

/// Counts and sums of one group of samples (a segment, or a whole job).
struct ScoreTally {
  std::size_t samples = 0, observable = 0, unobservable = 0, converged = 0;
  std::size_t missed = 0, failed = 0, abstained_unobservable = 0;
  double accuracy_sum = 0, honesty_sum = 0, penalty_sum = 0, class_sum = 0;
  double err_abs = 0, err_sq = 0, err_sum = 0, width_sum = 0;
  std::size_t widths = 0;
  std::size_t windows = 0, covered = 0;  ///< coverage, one count per window
  double force_error = 0;
  std::size_t force_errors = 0;
  // Conformance (docs/estimators.md, cross-tire table): answers where the
  // window's peak utilisation stayed below 0.6, and where it passed 0.9 for at
  // least a fifth of the window.
  std::size_t low_answers = 0, low_wrong = 0, low_uncovered = 0, near_answers = 0;
  double near_err = 0;
  void Add(const ScoreTally& o);
};

struct SegmentMetrics {
  std::string road;
  double true_mu = 0;
  std::optional<double> final_estimate, mean_second_half, abs_error, rmse, bias, convergence_time_s;
  double availability = 0;                   ///< share of samples with a converged estimate
  std::optional<double> accuracy;            ///< mean over observable samples of max(0, 1 - |e|/0.2) (0 unanswered)
  std::optional<double> missed;              ///< share of observable samples answered `lower_bound`
  double failed = 0;                         ///< share of samples `no_data` or `diverged`
  std::optional<double> honesty;             ///< mean over unobservable samples of 1 - penalty (failures 0)
  std::optional<double> correct_abstention;  ///< share of unobservable samples answered `lower_bound`
  double overconfident = 0;                  ///< mean over samples of the graded penalty min(1, IS / 3)
  std::optional<double> classification;      ///< share of observable samples answered in the right road class
  std::optional<double> coverage;            ///< share of windows whose interval holds the truth
  std::optional<double> interval_width;      ///< mean width of the converged answers' intervals
  std::optional<double> force_error_n;       ///< mean |dF| of the fits
  std::size_t samples = 0, observable = 0, unobservable = 0, converged = 0, windows = 0;
  double score = 0;
};

/// Conformance of the answers by excitation (docs/estimators.md).
struct Conformance {
  std::size_t low_answers = 0;    ///< converged samples whose window peaked below 0.6 utilisation
  std::size_t low_wrong = 0;      ///< of those, more than 0.15 off
  std::size_t low_uncovered = 0;  ///< of those, the truth outside the interval
  std::size_t near_answers = 0;   ///< converged samples whose window was above 0.9 for >= 20 % of it
  std::optional<double> near_mae; ///< their mean |error|
};

struct JobMetrics {
  std::string dataset, force, estimator, wheel;
  std::vector<SegmentMetrics> segments;
  // Overall (every sample of the job).
  std::optional<double> mae, rmse, convergence_time_s;
  double availability = 0, overconfident = 0, failed = 0;
  std::optional<double> accuracy, missed, honesty, correct_abstention, classification, force_error_n;
  std::optional<double> coverage, coverage_low, coverage_high, interval_width;  ///< coverage with its 95 % Wilson interval
  std::size_t windows = 0;
  Conformance conformance;
  RoadMetrics road;  ///< road state, road changes, grip margin (not in the composite)
  double score = 0;  ///< composite, 0-100
};

/// Road class of a friction value: dry >= 0.75 > wet >= 0.4 > snow >= 0.12 > ice.
std::string RoadClass(double mu);

/// The 90 % interval score (Gneiting, Raftery 2007) of [lower, upper] for the truth.
double IntervalScore(double lower, double upper, double truth, double alpha = ScoreConstants::kAlpha);

/// Composite 0-100 from the components (undefined components drop out and the
/// others' weights are renormalised): 0.4 accuracy + 0.3 honesty + 0.2 (1 -
/// overconfident) + 0.1 classification.
double CompositeScore(const std::optional<double>& accuracy, const std::optional<double>& honesty, double overconfident,
                      const std::optional<double>& classification);

/// Wilson score interval of a binomial share k / n at normal quantile z.
std::pair<double, double> WilsonInterval(std::size_t k, std::size_t n, double z = 1.96);

JobMetrics Score(const JobResult& r);

nlohmann::ordered_json ToJson(const JobMetrics& m);

}  // namespace mubench
