// The harness: suites, parallel runs equal to serial ones, shards that merge
// into the single-machine result, and the gate (passes on an identical run,
// fails on injected accuracy and latency regressions and on missing jobs).
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "benchmarks/harness/timing.h"
#include "core/error.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

const char* kTiny = R"(name: tiny
description: a small suite for the harness tests
datasets:
  - {label: two-roads, scenario: chicane, roads: [wet, snow], mode: concat, seed: 3, params: {duration_s: 5}}
  - {label: circle, scenario: circle, roads: [snow], mode: single, seed: 4, params: {duration_s: 10}}
forces: [truth, measured]
wheels: [fl, rl]
estimators:
  - {name: lm}
  - {name: rls}
  - {name: lm, label: lm-w1000, options: {window: "1000", step: "500"}}
)";

Suite Tiny() {
  testing::TempDir dir;
  testing::WriteText(dir / "tiny.yaml", kTiny);
  return LoadSuite(dir / "tiny.yaml");
}

// A timing key: every time is in ns (..._ns, ..._ns_per_sample), the raw
// timings are under "timing", the reference workload's pass count beside it.
bool IsTiming(const std::string& k) {
  return k == "timing" || k == "reference_workload_passes" || k.ends_with("_ns") || k.ends_with("_ns_per_sample");
}

// Everything but timings and provenance.
J Accuracy(J r) {
  r.erase("provenance");
  std::vector<std::string> top;
  for (auto it = r.begin(); it != r.end(); ++it)
    if (IsTiming(it.key())) top.push_back(it.key());
  for (const auto& k : top) r.erase(k);
  for (auto& j : r["jobs"]) {
    std::vector<std::string> drop;
    for (auto it = j.begin(); it != j.end(); ++it)
      if (IsTiming(it.key())) drop.push_back(it.key());
    for (const auto& k : drop) j.erase(k);
  }
  return r;
}

const J& TinyResults() {
  static const J r = [] {
    const Suite s = Tiny();
    return BuildResults(s, RunSuite(s, {.jobs = 1}), 0, 1);
  }();
  return r;
}

TEST(Harness, BuiltinSuitesLoad) {
  for (const char* name : {"paper", "quick", "roads", "full"}) {
    const Suite s = LoadSuite(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.datasets.empty());
    EXPECT_FALSE(s.estimators.empty());
  }
  EXPECT_GT(LoadSuite("full").datasets.size(), 50u);
  bool listed = false;
  for (const auto& [name, description] : BuiltinSuites()) listed = listed || name == "roads";
  EXPECT_TRUE(listed);
  EXPECT_THROW(LoadSuite("nonesuch.yaml"), InputError);
  testing::TempDir dir;
  testing::WriteText(dir / "bad.yaml", "name: x\ndatasets: [{scenario: chicane}]\nestimators: [{name: lm, options: {windw: 3}}]\n");
  try {
    LoadSuite(dir / "bad.yaml");
    ADD_FAILURE() << "accepted a bad option";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("windw"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
}

TEST(Harness, RoadsSuiteDrivesOverStretches) {
  const Suite s = LoadSuite("roads");
  std::map<std::string, const SuiteDataset*> by_label;
  for (const auto& d : s.datasets) by_label[d.label] = &d;
  for (const char* label : {"dry-ice", "ice-dry", "wet-snow", "snow-wet", "ice-patches-on-dry", "snow-patches-on-wet", "mu-split-dry-ice",
                            "mixed-country-road", "uniform-dry", "uniform-wet", "uniform-snow", "uniform-ice"})
    EXPECT_TRUE(by_label.count(label)) << label;
  const SuiteDataset& di = *by_label.at("dry-ice");
  EXPECT_EQ(di.mode, "continuous");
  EXPECT_EQ(di.roads, (std::vector<std::string>{"dry", "ice"}));
  EXPECT_EQ(di.road_start_m, (std::vector<double>{0, 313}));
  EXPECT_DOUBLE_EQ(di.distance_m, 626);
  EXPECT_EQ(by_label.at("mu-split-dry-ice")->mu_right, (std::vector<double>{0.9, 0.05, 0.9}));
  EXPECT_EQ(by_label.at("ice-patches-on-dry")->roads.size(), 9u);
  std::set<std::string> labels;
  for (const auto& e : s.estimators) labels.insert(e.label);
  for (const char* e : {"lm", "lm-seed", "exact", "exact_incremental", "lm_joint", "rls"}) EXPECT_TRUE(labels.count(e)) << e;
  EXPECT_EQ(s.wheels, (std::vector<std::string>{"fl", "rl"}));
}

TEST(Harness, SuiteStretchesAreCheckedWithTheirLine) {
  auto error_of = [](const std::string& datasets) {
    try {
      ParseSuite("name: t\nestimators: [{name: rls}]\ndatasets:\n" + datasets, "t.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("  - {scenario: chicane, stretches: [{road: dry}, {at_m: 5, road: mud}]}\n").find("t.yaml:4:66: key 'stretches[1].road'"),
            std::string::npos);
  EXPECT_NE(error_of("  - {scenario: chicane, roads: [dry], stretches: [{road: dry}]}\n").find("key 'roads': 'stretches' gives"),
            std::string::npos);
  EXPECT_NE(error_of("  - {scenario: chicane, mode: single, stretches: [{road: dry}]}\n").find("key 'mode'"), std::string::npos);
  EXPECT_NE(error_of("  - {scenario: chicane, distance_m: 100}\n").find("key 'distance_m': needs 'stretches'"), std::string::npos);
  EXPECT_NE(error_of("  - {scenario: chicane, stretches: [{road: dry}, {at_m: 50, road: ice}], distance_m: 40}\n").find("key 'distance_m'"),
            std::string::npos);
  EXPECT_EQ(error_of("  - {scenario: chicane, stretches: [{road: dry}, {at_m: 50, road: ice}], distance_m: 140}\n"), "");
}

TEST(Harness, ParallelRunEqualsSerialRun) {
  const Suite s = Tiny();
  const J parallel = BuildResults(s, RunSuite(s, {.jobs = 2}), 0, 1);
  EXPECT_EQ(Accuracy(parallel).dump(), Accuracy(TinyResults()).dump());
  EXPECT_EQ(TinyResults()["jobs"].size(), 2u * 2 * 2 * 3);
}

TEST(Harness, ShardsMergeIntoTheSingleRun) {
  const Suite s = Tiny();
  std::vector<J> shards;
  for (int i = 0; i < 3; ++i) shards.push_back(BuildResults(s, RunSuite(s, {.jobs = 1, .shard_index = i, .shard_count = 3}), i, 3));
  // The merged jobs are the single run's, in its order, whatever order the shards come in.
  const J single = Accuracy(TinyResults());
  EXPECT_EQ(Accuracy(MergeResults(shards))["jobs"].dump(), single["jobs"].dump());
  EXPECT_EQ(Accuracy(MergeResults({shards[2], shards[0], shards[1]}))["jobs"].dump(), single["jobs"].dump());
  EXPECT_THROW(MergeResults({shards[0], shards[0]}), InputError);  // a job twice
  {
    // Shards of different held-out splits (or split seeds) do not merge.
    J other = shards[1];
    other["provenance"]["split"] = "test";
    other["provenance"]["split_seed_hash"] = "abcd";
    EXPECT_THROW(MergeResults({shards[0], other, shards[2]}), InputError);
  }
  // A shard label that is not I/N with 0 <= I < N (the fuzzer's "0/interval_width1" read as 0 shards).
  for (const char* bad : {"0/interval_width1", "0/0", "3/3", "-1/3", "a/3", "0/"}) {
    J s = shards[0];
    s["provenance"]["shard"] = bad;
    EXPECT_THROW(MergeResults({s}), InputError) << bad;
  }
}

TEST(Harness, GatePassesOnAnIdenticalRun) {
  const GateResult g = Gate(TinyResults(), TinyResults());
  EXPECT_EQ(g.exit_code, 0) << g.table;
}

TEST(Harness, GateFailsOnAnAccuracyRegression) {
  // Every job of a row worse (the gate judges rows on evidence,
  // tests/test_accuracy_gate.cc): the tiny suite's rls row 5 points lower.
  J lower = TinyResults();
  for (auto& j : lower["jobs"])
    if (j["estimator"] == "rls" && j["score"].is_number()) j["score"] = j["score"].get<double>() - 5.0;
  GateResult g = Gate(TinyResults(), lower);
  // Four jobs per row: one-sided p >= 1/16, never below 0.01; the gate says so.
  EXPECT_EQ(g.exit_code, 0) << g.table;
  EXPECT_NE(g.table.find("rows have too few jobs for the paired test"), std::string::npos) << g.table;
  // One job per row cannot be significant: only a job that breaks fails alone.
  J broke = TinyResults();
  for (auto& j : broke["jobs"])
    if (j["estimator"] == "rls" && !j["mae"].is_null()) {
      j["mae"] = j["mae"].get<double>() + 0.5;
      break;
    }
  g = Gate(TinyResults(), broke);
  EXPECT_EQ(g.exit_code, 1);
  EXPECT_NE(g.table.find("REGRESSION"), std::string::npos);
}

TEST(Harness, GateFailsClosedOnMissingEntries) {
  J missing = TinyResults();
  J jobs = J::array();
  for (const auto& j : missing["jobs"])
    if (j["estimator"] != "rls") jobs.push_back(j);
  missing["jobs"] = jobs;
  EXPECT_EQ(Gate(missing, TinyResults()).exit_code, 2);  // baseline lacks an estimator
  EXPECT_EQ(Gate(TinyResults(), missing).exit_code, 2);
  J other = TinyResults();
  other["suite"] = "quick";
  EXPECT_EQ(Gate(TinyResults(), other).exit_code, 2);
}

TEST(Harness, GateFailsClosedOnMissingTimingPools) {
  // Timing that disappears is a mismatch, not "0 comparisons, pass".
  J no_timing = TinyResults();
  no_timing["timing"] = J::array();
  EXPECT_EQ(Gate(TinyResults(), no_timing).exit_code, 2);
  EXPECT_EQ(Gate(no_timing, TinyResults()).exit_code, 2);
  EXPECT_THROW(ValidateResults(no_timing, "r.json"), InputError);  // every job needs its pool
}

TEST(Harness, MalformedJobTimingsAreInputErrorsNamingTheKey) {
  auto message = [](const J& r) {
    try {
      ValidateResults(r, "r.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  J a = TinyResults();
  a["jobs"][0]["timing"].erase("solve_ns");
  EXPECT_NE(message(a).find("jobs[0].timing.solve_ns"), std::string::npos) << message(a);
  J b = TinyResults();
  b["jobs"][0]["timing"]["samples"] = "1000";
  EXPECT_NE(message(b).find("jobs[0].timing.samples"), std::string::npos) << message(b);
  J c = TinyResults();
  c["jobs"][0]["timing"]["samples"] = -1;
  EXPECT_NE(message(c).find("jobs[0].timing.samples"), std::string::npos) << message(c);
  J d = TinyResults();
  d["jobs"][0]["timing"]["solve_ns"][0] = J({{"histogram", {{1, "x"}}}, {"max_ns", 1}});
  EXPECT_NE(message(d).find("jobs[0].timing.solve_ns"), std::string::npos) << message(d);
  J e = TinyResults();
  e["timing"][0]["by_repetition"]["per_sample_ns"] = J(std::vector<double>(101, 1.0));
  EXPECT_NE(message(e).find("at most 100"), std::string::npos) << message(e);
  J f = TinyResults();
  f["timing"][0]["repetitions"] = -1.5;
  EXPECT_NE(message(f).find("timing[0].repetitions: expected a whole number"), std::string::npos) << message(f);
  // And the pools never crash on what validation would refuse.
  EXPECT_NO_THROW(PooledTiming(a["jobs"]));
  EXPECT_NO_THROW(PooledTiming(b["jobs"]));
}

TEST(Harness, MergedShardsFromTwoHostsAreNotTimingComparable) {
  const Suite s = Tiny();
  std::vector<J> shards;
  for (int i = 0; i < 2; ++i) shards.push_back(BuildResults(s, RunSuite(s, {.jobs = 1, .shard_index = i, .shard_count = 2, .repetitions = 5}), i, 2));
  const J same = MergeResults(shards);
  for (const auto& t : same["timing"]) EXPECT_TRUE(t.value("comparable", true));
  shards[1]["provenance"]["host"] = "elsewhere";
  const J mixed = MergeResults(shards);
  for (const auto& t : mixed["timing"]) EXPECT_FALSE(t.value("comparable", true));
  const GateResult g = Gate(same, mixed);
  EXPECT_EQ(g.exit_code, 0);
  EXPECT_NE(g.table.find("not compared (merged from shards timed on different hosts"), std::string::npos) << g.table;
}

TEST(Harness, GateRefusesToCompareAcrossScoreMajors) {
  EXPECT_EQ(TinyResults()["score_version"], kScoreVersion);
  J old = TinyResults();
  old["score_version"] = "1.0";  // another definition of the score: its numbers mean something else
  EXPECT_EQ(Gate(old, TinyResults()).exit_code, 2);
  EXPECT_EQ(Gate(TinyResults(), old).exit_code, 2);
  J minor = TinyResults();
  minor["score_version"] = VersionMajor(kScoreVersion) + ".9";  // an additive change: still comparable
  EXPECT_EQ(Gate(minor, TinyResults()).exit_code, 0);
  J unversioned = TinyResults();
  unversioned.erase("score_version");
  EXPECT_EQ(Gate(unversioned, TinyResults()).exit_code, 2);
  J schema1 = TinyResults();
  schema1["schema"] = "mubench.results/1";
  EXPECT_EQ(Gate(schema1, TinyResults()).exit_code, 2);
  EXPECT_EQ(VersionMajor("mubench.results/2.0"), "2");
  EXPECT_EQ(VersionMajor("12.3"), "12");
  EXPECT_EQ(VersionMajor("x.1"), "");
}

TEST(Harness, RunFolderHasEveryOutput) {
  testing::TempDir dir;
  WriteRunFolder(TinyResults(), dir / "run");
  for (const char* f : {"results.json", "leaderboard.md", "leaderboard.csv", "plots/error-per-road.svg", "plots/mu-two-roads-truth-fl.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("run/") + f))) << f;
  const std::string md = testing::ReadText(dir / "run/leaderboard.md");
  EXPECT_NE(md.find("| rank | group | estimator"), std::string::npos);
  EXPECT_EQ(TinyResults()["schema"], kResultsSchema);
  // results.json is written job by job, yet reads as the whole object dumped.
  EXPECT_EQ(testing::ReadText(dir / "run/results.json"), TinyResults().dump(1) + "\n");
}

TEST(Harness, StreamingWriterWritesWhatTheWholeJobsWould) {
  // The run's path (RunWriter: jobs reduced as they arrive, out of order,
  // series kept compact, plots per dataset) against results built from the
  // whole jobs: the same jobs, series, pooled timing, leaderboard and plots.
  const Suite s = Tiny();
  const auto whole = RunSuite(s, {.jobs = 2});
  const J inside = BuildResults(s, whole, 0, 1);
  testing::TempDir dir;
  {
    OutputFolder out(dir / "streamed", false);
    RunWriter writer(s, out, 0, 1);
    for (std::size_t k = whole.size(); k-- > 0;) writer.Add(k, whole[k]);  // last first: every job waits for the ones before it
    writer.Finish();
  }
  WriteRunFolder(inside, dir / "whole");
  const J streamed = J::parse(testing::ReadText(dir / "streamed/results.json"));
  EXPECT_EQ(streamed["jobs"], inside["jobs"]);
  EXPECT_EQ(streamed["timing"], inside["timing"]);
  EXPECT_EQ(testing::ReadText(dir / "streamed/leaderboard.md"), testing::ReadText(dir / "whole/leaderboard.md"));
  EXPECT_EQ(testing::ReadText(dir / "streamed/leaderboard.csv"), testing::ReadText(dir / "whole/leaderboard.csv"));
  for (const auto& f : std::filesystem::directory_iterator(dir / "whole/plots"))
    EXPECT_EQ(testing::ReadText(f.path()), testing::ReadText(dir / "streamed/plots" / f.path().filename())) << f.path().filename();
}

}  // namespace
}  // namespace mubench
