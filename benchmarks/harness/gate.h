#pragma once
// The regression gate: a run against a committed baseline. Accuracy and
// honesty metrics may not worsen beyond their tolerance; latency is compared
// as a ratio to the reference workload timed in the same run (so a slower
// machine does not fail it), with a generous tolerance. Missing or extra jobs
// or another suite are a mismatch, never a pass.
#include <string>

#include <nlohmann/json.hpp>

namespace mubench {

struct GateResult {
  int exit_code = 0;   ///< 0 pass, 1 regression, 2 files do not match
  std::string table;   ///< what changed (markdown)
};

struct GateTolerances {
  double mae = 0.02;                 ///< absolute increase allowed
  double overconfident = 0.01;       ///< absolute increase allowed
  double availability = 0.05;        ///< absolute decrease allowed
  double correct_abstention = 0.05;  ///< absolute decrease allowed
  double score = 2.0;                ///< decrease allowed (points)
  double latency_ratio = 3.0;        ///< allowed factor on (median latency / reference workload)
};

GateResult Gate(const nlohmann::ordered_json& baseline, const nlohmann::ordered_json& current, const GateTolerances& tol = {});

}  // namespace mubench
