#pragma once
// Scoring (docs/metrics.md): per job and road segment, and overall.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/runner.h"

namespace mubench {

struct SegmentMetrics {
  std::string road;
  double true_mu = 0;
  std::optional<double> final_estimate, mean_second_half, abs_error, rmse, bias, convergence_time_s;
  double availability = 0;           ///< share of samples with a converged estimate
  std::optional<double> correct_abstention;  ///< share of unobservable samples without a number
  double overconfident = 0;          ///< share of converged samples with |error| > 0.15
  std::optional<double> classification;      ///< share of converged samples in the right road class
  std::optional<double> force_error_n;       ///< mean |dF| of the fits
  std::size_t samples = 0, unobservable = 0, converged = 0;
};

struct JobMetrics {
  std::string dataset, force, estimator, wheel;
  std::vector<SegmentMetrics> segments;
  // Overall (segments pooled).
  std::optional<double> mae, rmse, convergence_time_s;
  double availability = 0, overconfident = 0;
  std::optional<double> correct_abstention, classification, force_error_n;
  double latency_median_ns = 0, latency_p99_ns = 0, latency_max_ns = 0;
  double score = 0;  ///< composite, 0-100
};

/// Road class of a friction value: dry >= 0.75 > wet >= 0.4 > snow >= 0.12 > ice.
std::string RoadClass(double mu);

JobMetrics Score(const JobResult& r);

nlohmann::ordered_json ToJson(const JobMetrics& m);
JobMetrics JobMetricsFromJson(const nlohmann::ordered_json& j);

}  // namespace mubench
