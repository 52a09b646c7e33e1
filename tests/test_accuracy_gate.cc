// The accuracy gate on evidence (benchmarks/harness/gate.h): per row, a
// one-sided paired Wilcoxon test of current against baseline, Holm-corrected
// across rows and metrics, and a practical threshold; a single job fails by
// itself only when it breaks. Synthetic runs shaped like `quick` (12 rows of
// 48 jobs).
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/results_schema.h"
#include "benchmarks/harness/timing.h"
#include "benchmarks/harness/metrics.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

J Results(const J& jobs) {
  return {{"schema", kResultsSchema}, {"score_version", kScoreVersion}, {"suite", "s"}, {"reference_workload_ns", 1000.0},
          {"timing", PooledTiming(jobs)}, {"jobs", jobs}};
}

// 4 estimators x 3 force sources x 48 jobs, each job its own difficulty.
J Baseline(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> score(20, 10);
  std::uniform_real_distribution<double> u(0, 1);
  J jobs = J::array();
  for (const char* f : {"truth", "linear_kf", "ukf"})
    for (const char* e : {"lm", "exact", "lm_joint", "rls"})
      for (int k = 0; k < 48; ++k)
        jobs.push_back({{"dataset", fmt::format("d#{}", k / 2)}, {"force", f}, {"estimator", e}, {"wheel", k % 2 ? "rl" : "fl"},
                        {"score", score(rng)}, {"bound_above_truth", 0.1 * u(rng)}, {"mae", 0.02 + 0.2 * u(rng)}, {"availability", 0.2 + 0.7 * u(rng)}});
  return jobs;
}

TEST(AccuracyGate, IdenticalRunsPass) {
  for (std::uint64_t s = 1; s <= 5; ++s) {
    const J b = Baseline(s);
    const GateResult g = Gate(Results(b), Results(b));
    EXPECT_EQ(g.exit_code, 0) << g.table;
  }
}

TEST(AccuracyGate, EveryJobThreePointsWorseFails) {
  const J b = Baseline(1);
  J c = b;
  for (auto& j : c) j["score"] = j["score"].get<double>() - 3.0;
  const GateResult g = Gate(Results(b), Results(c));
  EXPECT_EQ(g.exit_code, 1) << g.table;
  // One row alone three points worse: that row, and only it, regresses.
  J one = b;
  for (auto& j : one)
    if (j["estimator"] == "rls" && j["force"] == "ukf") j["score"] = j["score"].get<double>() - 3.0;
  const GateResult h = Gate(Results(b), Results(one));
  EXPECT_EQ(h.exit_code, 1) << h.table;
  EXPECT_NE(h.table.find("| rls \\| ukf | score |"), std::string::npos) << h.table;
  EXPECT_EQ(h.table.find("| lm \\| ukf | score |"), std::string::npos) << h.table;
  // Significant but below the practical threshold (1 point): not a regression.
  J small = b;
  for (auto& j : small) j["score"] = j["score"].get<double>() - 1.0;
  EXPECT_EQ(Gate(Results(b), Results(small)).exit_code, 0);
  // Claims above the truth 2 % more of the time in one row: a regression of its own.
  J less_honest = b;
  for (auto& j : less_honest)
    if (j["estimator"] == "lm" && j["force"] == "linear_kf") j["bound_above_truth"] = j["bound_above_truth"].get<double>() + 0.02;
  EXPECT_EQ(Gate(Results(b), Results(less_honest)).exit_code, 1);
  // Better everywhere: a pass.
  J better = b;
  for (auto& j : better) j["score"] = j["score"].get<double>() + 5.0;
  EXPECT_EQ(Gate(Results(b), Results(better)).exit_code, 0);
}

TEST(AccuracyGate, InstanceNoiseWithoutAShiftPasses) {
  // Every job moved by zero-mean noise (sd 3 points of score, and the
  // diagnostics likewise): with the correction across rows at most 1 of 100
  // draws may fail.
  int failed = 0;
  std::mt19937_64 rng(99);
  for (int draw = 0; draw < 100; ++draw) {
    const J b = Baseline(1000 + static_cast<std::uint64_t>(draw));
    J c = b;
    std::normal_distribution<double> n(0, 1);
    for (auto& j : c) {
      j["score"] = j["score"].get<double>() + 3.0 * n(rng);
      j["bound_above_truth"] = std::max(0.0, j["bound_above_truth"].get<double>() + 0.01 * n(rng));
      j["mae"] = std::max(0.0, j["mae"].get<double>() + 0.01 * n(rng));
      j["availability"] = std::clamp(j["availability"].get<double>() + 0.02 * n(rng), 0.0, 1.0);
    }
    failed += Gate(Results(b), Results(c)).exit_code != 0;
  }
  ::testing::Test::RecordProperty("failed_of_100", failed);
  EXPECT_LE(failed, 1);
}

TEST(AccuracyGate, AJobThatBreaksFailsByItself) {
  const J b = Baseline(3);
  J c = b;
  c[5]["score"] = c[5]["score"].get<double>() - 30.0;
  GateResult g = Gate(Results(b), Results(c));
  EXPECT_EQ(g.exit_code, 1) << g.table;
  EXPECT_NE(g.table.find("one job broke"), std::string::npos);
  J gone = b;
  gone[7]["mae"] = nullptr;
  EXPECT_EQ(Gate(Results(b), Results(gone)).exit_code, 1);
  J worse_mae = b;
  worse_mae[9]["mae"] = worse_mae[9]["mae"].get<double>() + 0.3;
  EXPECT_EQ(Gate(Results(b), Results(worse_mae)).exit_code, 1);
  // A job 10 points worse alone is within what one job varies by: no regression.
  J one = b;
  one[5]["score"] = one[5]["score"].get<double>() - 10.0;
  EXPECT_EQ(Gate(Results(b), Results(one)).exit_code, 0);
}

TEST(AccuracyGate, TheDirectionIsTheTestsNotTheMeans) {
  // One row: 40 jobs 1 point better, 8 jobs 20 points worse. The mean is 2.5
  // worse (past the threshold), but the signed ranks lean to the better side
  // (the 40 small gains outrank in number): the one-sided test of "worse" does
  // not reject, so no regression.
  const J b = Baseline(5);
  J c = b;
  int k = 0;
  for (auto& j : c)
    if (j["estimator"] == "lm" && j["force"] == "ukf") j["score"] = j["score"].get<double>() + (k++ < 40 ? 1.0 : -20.0);
  const GateResult g = Gate(Results(b), Results(c));
  EXPECT_EQ(g.exit_code, 0) << g.table;
  EXPECT_NE(g.table.find("| lm \\| ukf | score |"), std::string::npos) << g.table;  // listed as a change
}

TEST(AccuracyGate, RunsOfAnotherSplitOrSplitSeedAreAMismatch) {
  const J b = Baseline(6);
  J test = Results(b), other = Results(b);
  test["provenance"] = {{"split", "test"}, {"split_seed_hash", "aaaa"}};
  other["provenance"] = {{"split", "test"}, {"split_seed_hash", "bbbb"}};
  EXPECT_EQ(Gate(Results(b), test).exit_code, 2);
  EXPECT_EQ(Gate(test, other).exit_code, 2);
  EXPECT_EQ(Gate(test, test).exit_code, 0);
}

}  // namespace
}  // namespace mubench
