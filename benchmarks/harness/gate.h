#pragma once
// The regression gate: a run against a committed baseline. The score and
// its diagnostics (MAE, claims above the truth, availability) may not worsen beyond their tolerance, per job. Timing is
// compared per estimator and force source (benchmarks/harness/timing.h): the
// per-sample cost and the pooled solve p99 of each repetition, as ratios to
// the reference workload timed in the same run (so a slower machine does not
// fail it); a slowdown is a regression only when it is both larger than its
// effect threshold (median over median) and significant (one-sided
// Mann-Whitney U, p < timing_alpha), so noise does not flake and a real
// slowdown does not pass. Given reruns of the same suite (independent runs
// after the current one), a timing regression counts only when every rerun
// shows it as well: a real slowdown reproduces, a busy moment on a shared
// machine does not. Accuracy and honesty are compared on the current run. Missing or extra jobs or another suite are a
// mismatch, never a pass.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

struct GateResult {
  int exit_code = 0;   ///< 0 pass, 1 regression, 2 files do not match
  std::string table;   ///< what changed (markdown)
};

struct GateTolerances {
  double mae = 0.02;                 ///< absolute increase allowed
  double bound_above_truth = 0.01;   ///< absolute increase allowed (share of the time a claim is above the truth)
  double availability = 0.05;        ///< absolute decrease allowed
  double score = 2.0;                ///< decrease allowed (points of score 3)
  double per_sample_ratio = 1.5;     ///< slowdown factor of the per-sample cost that counts (median / median)
  double solve_ratio = 2.0;          ///< slowdown factor of the pooled solve p99 that counts
  double timing_alpha = 0.01;        ///< significance level of the Mann-Whitney U test
  int min_repetitions = 5;           ///< fewer repetitions on either side: timing not compared (said so)
};

GateResult Gate(const nlohmann::ordered_json& baseline, const nlohmann::ordered_json& current, const GateTolerances& tol = {},
                const std::vector<nlohmann::ordered_json>& reruns = {});

}  // namespace mubench
