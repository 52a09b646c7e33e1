#pragma once
// The regression gate: a run against a committed baseline. Accuracy and
// honesty are judged on evidence, per estimator and force source (a row):
// for the score, the share of time a claim was above the truth, the MAE and
// the availability, a one-sided paired Wilcoxon signed-rank test of the
// row's jobs, current against baseline, Holm-corrected across every gated
// row and metric; a change is a regression when that p is below
// accuracy_alpha and the row's mean change exceeds the metric's practical
// threshold (docs/metrics.md, "The gate"). A single job fails by itself only
// when it breaks: its score down by more than gross_score, its MAE up by more
// than gross_mae, or its estimate gone. Timing is compared per estimator and
// force source (benchmarks/harness/timing.h): the per-sample cost and the
// pooled solve p99 of each repetition, as ratios to the reference workload
// timed in the same run (so a slower machine does not fail it); a slowdown is
// a regression only when it is both larger than its effect threshold (median
// over median) and significant (one-sided Mann-Whitney U, p < timing_alpha),
// so noise does not flake and a real slowdown does not pass. Given reruns of
// the same suite (independent runs after the current one), a timing
// regression counts only when every rerun shows it as well. Missing or extra
// jobs or another suite are a mismatch, never a pass.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

struct GateResult {
  int exit_code = 0;   ///< 0 pass, 1 regression, 2 files do not match
  std::string table;   ///< what changed (markdown)
};

struct GateTolerances {
  // Practical thresholds: a row's mean change (current - baseline) that counts when significant.
  double mae = 0.02;                 ///< increase of a row's mean MAE
  double bound_above_truth = 0.01;   ///< increase of a row's mean share of time a claim is above the truth
  double availability = 0.05;        ///< decrease of a row's mean availability
  double score = 2.0;                ///< decrease of a row's mean score (points of score 3)
  double accuracy_alpha = 0.01;      ///< Holm-corrected level across every gated row and metric
  // A single job that breaks fails by itself.
  double gross_score = 25.0;         ///< a job's score down by more than this
  double gross_mae = 0.25;           ///< a job's MAE up by more than this (or its estimate gone)
  double per_sample_ratio = 1.5;     ///< slowdown factor of the per-sample cost that counts (median / median)
  double solve_ratio = 2.0;          ///< slowdown factor of the pooled solve p99 that counts
  double timing_alpha = 0.01;        ///< significance level of the Mann-Whitney U test
  int min_repetitions = 5;           ///< fewer repetitions on either side: timing not compared (said so)
};

GateResult Gate(const nlohmann::ordered_json& baseline, const nlohmann::ordered_json& current, const GateTolerances& tol = {},
                const std::vector<nlohmann::ordered_json>& reruns = {});

}  // namespace mubench
