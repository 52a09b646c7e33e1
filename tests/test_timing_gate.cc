// Timing: pooling per estimator (benchmarks/harness/timing.h) and the gate's
// slowdown test on synthetic timings (no timed assertion anywhere: the
// numbers are made up, the decisions are checked).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/timing.h"
#include "core/quantile.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

// A job of estimator `est` whose repetitions cost `compute_ns` each over
// 1000 samples, with the solves of each repetition, on the CPU clock; the
// wall clock shows `wall_factor` times as much (a busy machine's
// preemptions), and the reference pass after each repetition took
// `reference_cpu_ns` of CPU time.
J Job(const std::string& est, const std::vector<double>& compute_ns, const std::vector<std::vector<double>>& solves,
      double reference_cpu_ns = 1000, double wall_factor = 1) {
  JobTiming t;
  t.samples = 1000;
  t.observer_ns = t.observer_cpu_ns = 5000;
  for (std::size_t r = 0; r < compute_ns.size(); ++r) {
    TimingRun run;
    run.compute_cpu_ns = compute_ns[r];
    run.compute_ns = compute_ns[r] * wall_factor;
    run.solve_cpu_ns = solves[r];
    for (double x : solves[r]) run.solve_ns.push_back(x * wall_factor);
    run.fit_ns = run.solve_ns;
    run.reference_cpu_ns = reference_cpu_ns;
    run.reference_ns = reference_cpu_ns * wall_factor;
    t.runs.push_back(run);
  }
  J j = {{"dataset", "d"}, {"force", "truth"}, {"estimator", est}, {"wheel", "fl"}, {"mae", 0.1}, {"bound_above_truth", 0.0}, {"availability", 1.0},
         {"score", 50.0}};
  AddJobTiming(t, j);
  return j;
}

J Results(const J& jobs, double reference_ns = 1000) {
  return {{"schema", kResultsSchema}, {"score_version", kScoreVersion}, {"suite", "s"}, {"reference_workload_ns", reference_ns},
          {"timing", PooledTiming(jobs)}, {"jobs", jobs}};
}

// The same jobs as results of schema 3.3 and older: wall clock only.
J WallOnly(J jobs) {
  for (auto& j : jobs)
    for (const char* k : {"compute_cpu_ns", "solve_cpu_ns", "reference_ns", "reference_cpu_ns", "observer_cpu_ns"}) j["timing"].erase(k);
  return jobs;
}

// Five repetitions of a job whose per-sample cost is `ns` and whose 20
// solves cost about `solve_ns`, each value with multiplicative noise.
J NoisyJob(const std::string& est, double ns, double solve_ns, double noise, std::mt19937& rng, double reference_cpu_ns = 1000,
           double wall_factor = 1) {
  std::lognormal_distribution<double> f(0.0, noise);
  std::vector<double> compute;
  std::vector<std::vector<double>> solves(5);
  for (int r = 0; r < 5; ++r) {
    compute.push_back(ns * 1000 * f(rng));
    for (int k = 0; k < 20; ++k) solves[r].push_back(solve_ns * f(rng));
  }
  return Job(est, compute, solves, reference_cpu_ns, wall_factor);
}

TEST(Timing, PoolsPerEstimatorAcrossJobs) {
  J jobs = J::array();
  jobs.push_back(Job("a", {1000, 3000}, {{10, 20}, {30, 40}}));
  J second = Job("a", {2000, 1000}, {{50}, {60}});
  second["dataset"] = "e";
  jobs.push_back(second);
  jobs.push_back(Job("b", {500}, {{}}));
  const J pooled = PooledTiming(jobs);
  ASSERT_EQ(pooled.size(), 2u);
  const J& a = pooled[0];
  EXPECT_EQ(a["estimator"], "a");
  EXPECT_EQ(a["jobs"], 2);
  EXPECT_EQ(a["repetitions"], 2);
  EXPECT_EQ(a["solves"], 3);  // per repetition: 2 + 1
  // Repetition 1: (1000 + 2000) / 2000 samples = 1.5; repetition 2: 4000 / 2000 = 2.
  EXPECT_EQ(a["by_repetition"]["per_sample_ns"], J({1.5, 2.0}));
  // The observer: 2 x 5000 ns over 2000 samples.
  EXPECT_DOUBLE_EQ(a["observer_ns_per_sample"].get<double>(), 5.0);
  // Solve p99 of repetition 1 over {10, 20, 50} (the order statistic at floor(0.99 x 2) = 1): 20; of repetition 2 over {30, 40, 60}: 40.
  EXPECT_EQ(a["by_repetition"]["solve_p99_ns"], J({20, 40}));
  EXPECT_EQ(a["solve_max_ns"], 50);  // the median of 50 and 60 (the lower middle)
  const J& b = pooled[1];
  EXPECT_TRUE(b["solve_p99_ns"].is_null());
  EXPECT_EQ(b["by_repetition"]["solve_p99_ns"], J::array());
  // Each job keeps its raw timings, so merged shards pool the same way.
  EXPECT_EQ(jobs[0]["timing"]["compute_ns"], J({1000, 3000}));
  // The job's per-sample cost: the median of its repetitions, 1 and 3 ns (the lower middle of two).
  EXPECT_DOUBLE_EQ(jobs[0]["per_sample_ns"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(a["per_sample_ns"].get<double>(), 1.5);
}

TEST(Timing, ManySolvesAreStoredAsAHistogramAndPoolWithin2Percent) {
  // A job solving at every sample (exact_incremental) stores a histogram per
  // repetition; pooled with a job that stored its values, the percentiles are
  // within one bucket (2.2 %) of the exact ones and the maximum is exact.
  std::mt19937 rng(9);
  std::lognormal_distribution<double> f(std::log(3000.0), 0.5);
  std::vector<double> many, few;
  for (int i = 0; i < 5000; ++i) many.push_back(std::round(f(rng)));
  for (int i = 0; i < 40; ++i) few.push_back(std::round(f(rng)));
  J jobs = J::array();
  jobs.push_back(Job("x", {1e6}, {many}));
  J second = Job("x", {1e6}, {few});
  second["dataset"] = "e";
  jobs.push_back(second);
  ASSERT_TRUE(jobs[0]["timing"]["solve_ns"][0].is_object());
  EXPECT_EQ(jobs[0]["timing"]["solve_ns"][0]["count"], 5000);
  ASSERT_TRUE(jobs[1]["timing"]["solve_ns"][0].is_array());
  const J pooled = PooledTiming(jobs);
  std::vector<double> all = many;
  all.insert(all.end(), few.begin(), few.end());
  EXPECT_EQ(pooled[0]["solves"], 5040);
  for (const auto& [key, q] : {std::pair<const char*, double>{"solve_p50_ns", 0.5}, {"solve_p99_ns", 0.99}}) {
    const double exact = Quantile(all, q);
    EXPECT_NEAR(pooled[0][key].get<double>() / exact, 1.0, 0.022) << key;
  }
  EXPECT_EQ(pooled[0]["solve_max_ns"].get<double>(), *std::max_element(all.begin(), all.end()));
}

TEST(TimingGate, AThreeTimesSlowerSolveFails) {
  std::mt19937 rng(1);
  J base = J::array(), cur = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.1, rng));
  cur.push_back(NoisyJob("lm", 50, 60000, 0.1, rng));
  const GateResult g = Gate(Results(base), Results(cur));
  EXPECT_EQ(g.exit_code, 1) << g.table;
  EXPECT_NE(g.table.find("solve_p99 / reference (CPU clock)"), std::string::npos) << g.table;
  EXPECT_NE(g.table.find("REGRESSION"), std::string::npos);
}

TEST(TimingGate, AThreeTimesSlowerPerSampleCostFails) {
  std::mt19937 rng(2);
  J base = J::array(), cur = J::array();
  base.push_back(NoisyJob("rls", 40, 5000, 0.1, rng));
  cur.push_back(NoisyJob("rls", 120, 5000, 0.1, rng));
  const GateResult g = Gate(Results(base), Results(cur));
  EXPECT_EQ(g.exit_code, 1) << g.table;
  EXPECT_NE(g.table.find("per_sample / reference (CPU clock)"), std::string::npos) << g.table;
}

TEST(TimingGate, NoisyButUnchangedTimingsPass) {
  // 200 pairs of runs with 30 % noise on every value (more than this machine
  // shows between runs): none may fail.
  std::mt19937 rng(3);
  int failures = 0;
  for (int trial = 0; trial < 200; ++trial) {
    J base = J::array(), cur = J::array();
    base.push_back(NoisyJob("lm", 50, 20000, 0.3, rng));
    cur.push_back(NoisyJob("lm", 50, 20000, 0.3, rng));
    failures += Gate(Results(base), Results(cur)).exit_code != 0;
  }
  EXPECT_EQ(failures, 0);
}

TEST(TimingGate, ASmallSlowdownOrASingleSlowRepetitionPasses) {
  std::mt19937 rng(4);
  // 1.2x slower, consistently: significant but below the effect threshold.
  J base = J::array(), cur = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.02, rng));
  cur.push_back(NoisyJob("lm", 60, 24000, 0.02, rng));
  EXPECT_EQ(Gate(Results(base), Results(cur)).exit_code, 0);
  // One repetition of five 10x slower (a busy moment): large but not significant, and the median is unmoved.
  J spike = J::array();
  spike.push_back(Job("lm", {50000, 50000, 500000, 50000, 50000}, std::vector<std::vector<double>>(5, std::vector<double>(20, 20000))));
  spike[0]["timing"]["solve_ns"][2] = J(std::vector<double>(20, 200000));
  J steady = J::array();
  steady.push_back(Job("lm", {50000, 50000, 50000, 50000, 50000}, std::vector<std::vector<double>>(5, std::vector<double>(20, 20000))));
  J spiky = Results(steady);
  spiky["timing"] = PooledTiming(spike);
  spiky["jobs"] = spike;
  EXPECT_EQ(Gate(Results(steady), spiky).exit_code, 0);
}

TEST(TimingGate, ASlowerMachineIsNotARegression) {
  // Everything 3x slower, the reference workload too.
  std::mt19937 rng(5);
  J base = J::array(), cur = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  cur.push_back(NoisyJob("lm", 150, 60000, 0.05, rng, 3000));
  EXPECT_EQ(Gate(Results(base, 1000), Results(cur, 3000)).exit_code, 0);
  // The same on the wall clock alone (results of schema 3.3 and older).
  EXPECT_EQ(Gate(Results(WallOnly(base), 1000), Results(WallOnly(cur), 3000)).exit_code, 0);
}

TEST(TimingGate, PreemptionOnTheWallClockIsNotARegression) {
  // A busy machine: every wall time 3x (the job waited for a core), the
  // CPU times as before. The gate reads the CPU clock and passes; on the
  // wall clock alone the same run would fail.
  std::mt19937 rng(10);
  J base = J::array(), busy = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  busy.push_back(NoisyJob("lm", 50, 20000, 0.05, rng, 1000, 3.0));
  const GateResult g = Gate(Results(base), Results(busy));
  EXPECT_EQ(g.exit_code, 0) << g.table;
  EXPECT_EQ(Gate(Results(WallOnly(base)), Results(WallOnly(busy))).exit_code, 1);
}

TEST(TimingGate, EachRepetitionIsDividedByItsOwnReferencePass) {
  // The machine slowed down for the current run (the reference pass took
  // 1.4x the CPU time, a sibling hyperthread busy): so did the code; no
  // regression. Twice as slow against an unchanged reference: a regression.
  std::mt19937 rng(11);
  J base = J::array(), slowed_machine = J::array(), slowed_code = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  slowed_machine.push_back(NoisyJob("lm", 70, 28000, 0.05, rng, 1400));
  slowed_code.push_back(NoisyJob("lm", 100, 40000, 0.05, rng));
  EXPECT_EQ(Gate(Results(base), Results(slowed_machine)).exit_code, 0);
  const GateResult g = Gate(Results(base), Results(slowed_code));
  EXPECT_EQ(g.exit_code, 1) << g.table;
  EXPECT_NE(g.table.find("lm | truth | per_sample / reference (CPU clock)"), std::string::npos) << g.table;
}

TEST(TimingGate, ARepetitionWithoutASampledSolveIsLeftOut) {
  // The CPU clock samples solves (core/stopwatch.h): a repetition may have
  // none; the solve comparison uses the others and says so when too few.
  std::vector<std::vector<double>> solves(5, std::vector<double>(20, 20000));
  J base = J::array(), cur = J::array();
  base.push_back(Job("lm", {50000, 50000, 50000, 50000, 50000}, solves));
  solves[3].clear();
  cur.push_back(Job("lm", {50000, 50000, 50000, 50000, 50000}, solves));
  const J rows = PooledTiming(cur);
  EXPECT_TRUE(rows[0]["by_repetition"]["solve_p99_cpu_ns"][3].is_null());
  const GateResult g = Gate(Results(base), Results(cur));
  EXPECT_EQ(g.exit_code, 0) << g.table;
  EXPECT_NE(g.table.find("solve_p99 / reference (CPU clock) | 5 repetitions | 4 repetitions"), std::string::npos) << g.table;
}

TEST(TimingGate, TooFewRepetitionsAreNotComparedAndSaySo) {
  J base = J::array(), cur = J::array();
  base.push_back(Job("lm", {50000}, {{20000}}));
  cur.push_back(Job("lm", {500000}, {{200000}}));
  const GateResult g = Gate(Results(base), Results(cur));
  EXPECT_EQ(g.exit_code, 0);
  EXPECT_NE(g.table.find("not compared (fewer than 5)"), std::string::npos) << g.table;
}

TEST(TimingGate, ASlowdownCountsOnlyWhenEveryRerunShowsIt) {
  std::mt19937 rng(6);
  J base = J::array(), slow = J::array(), slow_again = J::array(), normal = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  slow.push_back(NoisyJob("lm", 150, 20000, 0.05, rng));
  slow_again.push_back(NoisyJob("lm", 150, 20000, 0.05, rng));
  normal.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  // One disturbed run, then a rerun at the usual speed: shown, not counted.
  const GateResult once = Gate(Results(base), Results(slow), {}, {Results(normal)});
  EXPECT_EQ(once.exit_code, 0) << once.table;
  EXPECT_NE(once.table.find("not reproduced, not counted (rerun 1: x"), std::string::npos) << once.table;
  EXPECT_NE(once.table.find("1 not reproduced in 1 rerun(s)"), std::string::npos) << once.table;
  // A real slowdown shows in every run.
  const GateResult twice = Gate(Results(base), Results(slow), {}, {Results(slow_again)});
  EXPECT_EQ(twice.exit_code, 1) << twice.table;
  EXPECT_NE(twice.table.find("| REGRESSION (rerun 1: x"), std::string::npos) << twice.table;
  // Two reruns: one that does not reproduce it is enough to discount it.
  EXPECT_EQ(Gate(Results(base), Results(slow), {}, {Results(slow_again), Results(normal)}).exit_code, 0);
  EXPECT_EQ(Gate(Results(base), Results(slow), {}, {Results(slow_again), Results(slow_again)}).exit_code, 1);
}

TEST(TimingGate, AnAccuracyRegressionIsNotExcusedByARerun) {
  std::mt19937 rng(7);
  J base = J::array(), cur = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  cur.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  cur[0]["mae"] = 0.5;
  const GateResult g = Gate(Results(base), Results(cur), {}, {Results(base)});
  EXPECT_EQ(g.exit_code, 1) << g.table;
}

TEST(TimingGate, ARerunOfAnotherSuiteOrOtherJobsIsAMismatch) {
  std::mt19937 rng(8);
  J base = J::array();
  base.push_back(NoisyJob("lm", 50, 20000, 0.05, rng));
  J other = Results(base);
  other["suite"] = "t";
  EXPECT_EQ(Gate(Results(base), Results(base), {}, {other}).exit_code, 2);
  J more = base;
  J extra = NoisyJob("lm", 50, 20000, 0.05, rng);
  extra["dataset"] = "e";
  more.push_back(extra);
  const GateResult g = Gate(Results(base), Results(base), {}, {Results(more)});
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.table.find("rerun 1 does not have the current run's jobs"), std::string::npos) << g.table;
}

}  // namespace
}  // namespace mubench
