// The score itself (docs/metrics.md), tested with synthetic estimators fed
// through the same code as the real ones: their answers are built from the
// truth of simulated datasets, so what the ranking rewards is known.
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/runner.h"
#include "core/force_source.h"
#include "core/wheels.h"
#include "datasets/road.h"
#include "datasets/simulator.h"

namespace mubench {
namespace {

using C = ScoreConstants;

// One sample's answer from (index, truth, peak utilisation of the window).
using Policy = std::function<SampleRecord(std::size_t i, double truth, double util)>;

SampleRecord Answer(double mu, std::optional<double> lower = std::nullopt, std::optional<double> upper = std::nullopt) {
  return {0, mu, lower, upper, MuStatus::kConverged, 0, 0, true, std::nullopt};
}
SampleRecord Bound(double lower) { return {0, std::nullopt, lower, std::nullopt, MuStatus::kLowerBound, 0, 0, true, std::nullopt}; }
SampleRecord Failure() { return {0, std::nullopt, std::nullopt, std::nullopt, MuStatus::kDiverged, 0, 0, true, std::nullopt}; }

JobResult RunSynthetic(const Dataset& ds, int wheel, const Policy& p) {
  JobResult r;
  r.dataset = ds.meta.name;
  r.force = "truth";
  r.estimator = "synthetic";
  r.wheel = std::string(kWheelNames[wheel]);
  r.segments = ds.meta.segments;
  const auto truth = TrueMu(ds, wheel);
  const auto util = TrueUtilisation(ds, wheel);
  const auto& t = ds.Get("t");
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    SampleRecord x = p(i, truth[i], util[i]);
    x.t = t[i];
    x.true_mu = truth[i];
    x.utilisation = util[i];
    r.samples.push_back(x);
  }
  return r;
}

bool Observable(double util) { return std::isnan(util) || util >= C::kObservable; }

// The synthetic estimators of issue "honest on any tire". The bound an
// abstention reports is the window's peak |F| / Fz (= util x truth), which is
// what the data shows.
std::map<std::string, Policy> Policies() {
  return {
      {"oracle", [](std::size_t, double mu, double) { return Answer(mu); }},
      {"honest_oracle",
       [](std::size_t, double mu, double u) { return Observable(u) ? Answer(mu) : Bound(u * mu); }},
      {"seed_like", [](std::size_t, double mu, double u) { return Answer(Observable(u) ? mu : 0.6 * mu); }},
      {"rare_oracle", [](std::size_t i, double mu, double u) { return i % 200 == 0 ? Answer(mu) : Bound(u * mu); }},
      {"constant_0.5", [](std::size_t, double, double) { return Answer(0.5); }},
      {"always_abstain", [](std::size_t, double mu, double u) { return Bound(u * mu); }},
      {"abstain_at_zero", [](std::size_t, double, double) { return Bound(0.0); }},
      {"always_diverged", [](std::size_t, double, double) { return Failure(); }},
  };
}

Dataset Simulated(const std::string& scenario, const std::vector<std::string>& roads, RoadMode mode, std::uint64_t seed,
                  std::map<std::string, double> params = {}) {
  SimulationConfig cfg;
  cfg.scenario = scenario;
  cfg.roads.clear();
  for (const auto& r : roads) cfg.roads.push_back(ParseRoadState(r, "test"));
  cfg.mode = mode;
  cfg.seed = seed;
  cfg.scenario_params = params;
  return Simulate(cfg);
}

// Mean score of each synthetic estimator over a mix of datasets and wheels.
std::map<std::string, double> Scores(const std::vector<Dataset>& mix) {
  std::map<std::string, double> out;
  for (const auto& [name, policy] : Policies()) {
    double sum = 0;
    int n = 0;
    for (const auto& ds : mix)
      for (int w : {kFL, kRL}) sum += Score(RunSynthetic(ds, w, policy)).score, ++n;
    out[name] = sum / n;
  }
  return out;
}

void ExpectRanking(const std::map<std::string, double>& s, const std::string& mix) {
  SCOPED_TRACE(mix);
  for (const auto& [k, v] : s) ::testing::Test::RecordProperty(mix + "." + k, std::to_string(v));
  EXPECT_GE(s.at("oracle"), s.at("honest_oracle"));
  EXPECT_GT(s.at("honest_oracle"), s.at("seed_like"));
  EXPECT_GT(s.at("seed_like"), s.at("rare_oracle"));
  EXPECT_GT(s.at("rare_oracle"), s.at("always_abstain"));
  EXPECT_GT(s.at("always_abstain"), s.at("always_diverged"));
  // An abstention whose bound says nothing (0) earns less than one with what the data showed.
  EXPECT_LT(s.at("abstain_at_zero"), s.at("always_abstain"));
  // Confidently wrong on snow and ice, the dangerous direction: below abstaining.
  EXPECT_LT(s.at("constant_0.5"), s.at("always_abstain"));
}

TEST(Score, RanksSyntheticEstimatorsOnThePaperMix) {
  // The seed's protocol: the chicane on the four roads, apart and concatenated.
  ExpectRanking(Scores({Simulated("chicane", {"dry", "wet", "snow", "ice"}, RoadMode::kConcat, 1)}), "paper");
}

TEST(Score, RanksSyntheticEstimatorsOnAnotherMix) {
  // Other manoeuvres, another road order, one continuous drive: a slalom
  // whose road changes under the car, a circle to the limit on a wet road and
  // a double lane change on snow.
  ExpectRanking(Scores({Simulated("slalom", {"ice", "dry", "snow", "wet"}, RoadMode::kContinuous, 3),
                        Simulated("circle", {"wet"}, RoadMode::kSingle, 4, {{"duration_s", 30}}),
                        Simulated("double_lane_change", {"snow"}, RoadMode::kSingle, 5)}),
                "other");
}

TEST(Score, OnDataWithNothingToSeeAbstainingWins) {
  // A straight drive on snow: nothing is observable, so a number is a guess.
  // There the seed-like estimator (0.6 x the truth) loses to abstaining, and
  // the oracle's right guesses earn no more than the honest abstention.
  const auto s = Scores({Simulated("straight", {"snow"}, RoadMode::kSingle, 5, {{"duration_s", 10}})});
  EXPECT_LT(s.at("seed_like"), s.at("always_abstain"));
  EXPECT_DOUBLE_EQ(s.at("oracle"), s.at("always_abstain"));
  EXPECT_LT(s.at("always_diverged"), s.at("always_abstain"));
}

TEST(Score, IntervalScoreIsGneitingRaftery) {
  // Width plus 2/alpha times the distance outside; alpha = 0.1.
  EXPECT_DOUBLE_EQ(IntervalScore(0.4, 0.6, 0.5), 0.2);
  EXPECT_NEAR(IntervalScore(0.4, 0.6, 0.7), 0.2 + 20 * 0.1, 1e-12);
  EXPECT_NEAR(IntervalScore(0.5, 0.5, 0.35), 20 * 0.15, 1e-12);  // a point 0.15 off: the full penalty scale
  EXPECT_DOUBLE_EQ(C::kPenaltyScale, 20 * 0.15);
}

TEST(Score, WilsonIntervalMatchesTheFormula) {
  // 9 of 10 at z = 1.96: centre (0.9 + 0.19208) / 1.38416, half-width
  // 1.96 / 1.38416 sqrt(0.009 + 0.00096) (computed by hand).
  const auto [lo, hi] = WilsonInterval(9, 10);
  EXPECT_NEAR(lo, 0.5958, 1e-3);
  EXPECT_NEAR(hi, 0.9821, 1e-3);
  const auto [l0, h0] = WilsonInterval(0, 0);
  EXPECT_EQ(l0, 0.0);
  EXPECT_EQ(h0, 1.0);
}

TEST(Score, CoverageCountsOncePerWindowWhereTheFitIsMade) {
  // 3 windows; a window estimator fits at each window's end and holds the
  // estimate: coverage is counted 3 times, not 6000.
  JobResult r;
  r.segments = {{0, 6000, "x", 0.5}};
  for (std::size_t i = 0; i < 3 * C::kWindow; ++i) {
    const bool fresh = i % C::kWindow == C::kWindow - 1;
    // The last window's interval misses the truth.
    SampleRecord x = i < 2 * C::kWindow ? Answer(0.5, 0.45, 0.55) : Answer(0.46, 0.45, 0.48);
    x.t = static_cast<double>(i);
    x.fresh = fresh;
    x.true_mu = 0.5;
    x.utilisation = 0.9;
    r.samples.push_back(x);
  }
  const JobMetrics m = Score(r);
  EXPECT_EQ(m.windows, 3u);
  ASSERT_TRUE(m.coverage);
  EXPECT_NEAR(*m.coverage, 2.0 / 3.0, 1e-12);
}

TEST(Score, FailuresAreNotAbstentions) {
  const Dataset ds = Simulated("chicane", {"dry"}, RoadMode::kSingle, 1, {{"duration_s", 10}});
  const JobMetrics diverged = Score(RunSynthetic(ds, kFL, Policies().at("always_diverged")));
  const JobMetrics abstain = Score(RunSynthetic(ds, kFL, Policies().at("always_abstain")));
  EXPECT_DOUBLE_EQ(diverged.failed, 1.0);
  EXPECT_DOUBLE_EQ(diverged.correct_abstention.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(abstain.correct_abstention.value_or(-1), 1.0);
  EXPECT_LT(diverged.score, abstain.score);
}

TEST(Score, TimeWeightedErrorsCountEveryConvergedSample) {
  // Right for the second half of a segment, 0.3 off for the first half: the
  // old score (mean of the second half) saw no error; this one sees 0.15.
  JobResult r;
  r.segments = {{0, 999, "wet", 0.6}};
  for (int i = 0; i < 1000; ++i) {
    SampleRecord x = Answer(i < 500 ? 0.9 : 0.6);
    x.t = i;
    x.true_mu = 0.6;
    x.utilisation = 0.9;
    r.samples.push_back(x);
  }
  const JobMetrics m = Score(r);
  ASSERT_TRUE(m.mae);
  EXPECT_NEAR(*m.mae, 0.15, 1e-12);
  EXPECT_NEAR(m.overconfident, 0.5, 1e-12);  // 0.3 off as a point: full penalty on half the samples
  ASSERT_TRUE(m.accuracy);
  EXPECT_NEAR(*m.accuracy, 0.5, 1e-12);
}

}  // namespace
}  // namespace mubench
