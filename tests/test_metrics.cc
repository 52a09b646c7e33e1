// The score itself (docs/metrics.md), tested with synthetic estimators fed
// through the same code as the real ones: their answers are built from the
// truth of simulated datasets, so what the ranking rewards is known.
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "core/force_source.h"
#include "core/wheels.h"
#include "datasets/road.h"
#include "datasets/simulator.h"
#include "estimators/registry.h"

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

// The synthetic estimators. A bound is the window's peak |F| / Fz (= util x
// truth), what the data shows; "abstain" says nothing ([0, 2]).
std::map<std::string, Policy> Policies() {
  return {
      {"oracle", [](std::size_t, double mu, double) { return Answer(mu); }},
      {"honest_oracle",
       [](std::size_t, double mu, double u) { return Observable(u) ? Answer(mu) : Bound(u * mu); }},
      {"seed_like", [](std::size_t, double mu, double u) { return Answer(Observable(u) ? mu : 0.6 * mu); }},
      {"rare_oracle", [](std::size_t i, double mu, double u) { return i % 20 == 0 ? Answer(mu) : Bound(u * mu); }},
      {"constant_0.5", [](std::size_t, double, double) { return Answer(0.5); }},
      {"bound_only", [](std::size_t, double mu, double u) { return Bound(u * mu); }},
      {"always_abstain", [](std::size_t, double, double) { return Bound(0.0); }},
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

// `guesses_lose`: the mix is mostly below the grip's plateau, where a
// seed-like estimator's points are guesses.
void ExpectRanking(const std::map<std::string, double>& s, const std::string& mix, bool guesses_lose) {
  SCOPED_TRACE(mix);
  for (const auto& [k, v] : s) ::testing::Test::RecordProperty(mix + "." + k, std::to_string(v));
  EXPECT_DOUBLE_EQ(s.at("oracle"), 100.0);  // zero width at the truth
  EXPECT_GT(s.at("oracle"), s.at("honest_oracle"));
  EXPECT_GT(s.at("honest_oracle"), s.at("rare_oracle"));
  EXPECT_GE(s.at("rare_oracle"), s.at("bound_only"));
  EXPECT_GT(s.at("bound_only"), s.at("always_abstain"));
  // Saying nothing and failing both earn the prior's skill, 0.
  EXPECT_DOUBLE_EQ(s.at("always_abstain"), 0.0);
  EXPECT_DOUBLE_EQ(s.at("always_diverged"), 0.0);
  // Points without intervals where nothing is observable, and a constant
  // confidently wrong on snow and ice: worse than knowing nothing.
  EXPECT_LT(s.at("constant_0.5"), s.at("always_diverged"));
  if (guesses_lose) {
    EXPECT_LT(s.at("seed_like"), s.at("always_diverged"));
  }
  EXPECT_LT(s.at("seed_like"), s.at("honest_oracle"));
}

TEST(Score, RanksSyntheticEstimatorsOnThePaperMix) {
  // The seed's protocol: the chicane on the four roads, apart and concatenated.
  ExpectRanking(Scores({Simulated("chicane", {"dry", "wet", "snow", "ice"}, RoadMode::kConcat, 1)}), "paper", true);
}

TEST(Score, RanksSyntheticEstimatorsOnAnotherMix) {
  // Other manoeuvres, another road order, one continuous drive: a slalom
  // whose road changes under the car, a circle to the limit on a wet road and
  // a double lane change on snow.
  ExpectRanking(Scores({Simulated("slalom", {"ice", "dry", "snow", "wet"}, RoadMode::kContinuous, 3),
                        Simulated("circle", {"wet"}, RoadMode::kSingle, 4, {{"duration_s", 30}}),
                        Simulated("double_lane_change", {"snow"}, RoadMode::kSingle, 5)}),
                "other", false);
}

TEST(Score, IntervalScoreIsGneitingRaftery) {
  // Width plus 2/alpha times the distance outside; alpha = 0.1; uncapped.
  EXPECT_DOUBLE_EQ(IntervalScore(0.4, 0.6, 0.5), 0.2);
  EXPECT_NEAR(IntervalScore(0.4, 0.6, 0.7), 0.2 + 20 * 0.1, 1e-12);
  EXPECT_NEAR(IntervalScore(0.5, 0.5, 0.35), 20 * 0.15, 1e-12);
  EXPECT_NEAR(IntervalScore(0.9, 0.9, 0.05), 20 * 0.85, 1e-12);  // the old cap made this 3
  const IntervalScoreParts p = IntervalScoreOf(0.5, 0.7, 0.3);
  EXPECT_NEAR(p.width, 0.2, 1e-12);
  EXPECT_NEAR(p.below, 4.0, 1e-12);  // the truth below the interval: a claim above the real friction
  EXPECT_EQ(p.above, 0.0);
}

TEST(Score, EveryStatusIsAnIntervalInTheFrictionRange) {
  using S = MuStatus;
  auto iv = [](S s, std::optional<double> mu, std::optional<double> l, std::optional<double> u) {
    const PredictiveInterval p = IntervalOf(s, mu, l, u);
    return std::pair{p.lower, p.upper};
  };
  EXPECT_EQ(iv(S::kConverged, 0.5, 0.4, 0.7), std::pair(0.4, 0.7));
  EXPECT_EQ(iv(S::kConverged, 0.5, std::nullopt, std::nullopt), std::pair(0.5, 0.5));  // a point without an interval
  EXPECT_EQ(iv(S::kConverged, 0.5, 0.6, 0.7), std::pair(0.5, 0.7));                    // widened to hold its point
  EXPECT_EQ(iv(S::kConverged, 2.5, std::nullopt, 3.0), std::pair(2.0, 2.0));            // clipped to [0, 2]
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, 0.3, std::nullopt), std::pair(0.3, 2.0));
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, 0.3, 0.8), std::pair(0.3, 0.8));
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, 0.5, 0.3), std::pair(0.5, 2.0));  // an upper end below the bound is ignored
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, std::nullopt, 0.8), std::pair(0.0, 0.8));
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, std::nullopt, std::nullopt), std::pair(0.0, 2.0));
  EXPECT_EQ(iv(S::kLowerBound, std::nullopt, NAN, std::nullopt), std::pair(0.0, 2.0));
  EXPECT_EQ(iv(S::kNoData, std::nullopt, 0.3, 0.5), std::pair(0.0, 2.0));
  EXPECT_EQ(iv(S::kDiverged, 0.5, 0.3, 0.5), std::pair(0.0, 2.0));
}

// Expected score of reporting [l, u] when the truth is drawn from `ys`
// (equally likely values), by the rule `rule`.
template <class Rule>
double Expected(const std::vector<double>& ys, const std::vector<double>& p, double l, double u, Rule rule) {
  double e = 0;
  for (std::size_t i = 0; i < ys.size(); ++i) e += p[i] * rule(l, u, ys[i]);
  return e;
}

// The (l, u) on a grid of step `h` over [0, 2] that minimises the expected
// score; the score is separable for the interval score, not for the capped
// rule, so the search is over the whole grid in both cases.
template <class Rule>
std::pair<double, double> GridMinimum(const std::vector<double>& ys, const std::vector<double>& p, double h, Rule rule) {
  const int n = static_cast<int>(std::lround(2.0 / h));
  double best = INFINITY;
  std::pair<double, double> arg{NAN, NAN};
  for (int a = 0; a <= n; ++a)
    for (int b = a; b <= n; ++b) {
      const double e = Expected(ys, p, a * h, b * h, rule);
      if (e < best - 1e-12) best = e, arg = {a * h, b * h};
    }
  return arg;
}

const auto kIs = [](double l, double u, double y) { return IntervalScore(l, u, y); };
const auto kOldCapped = [](double l, double u, double y) { return std::min(1.0, IntervalScore(l, u, y) / 3.0); };

TEST(Score, ProperOnADiscreteMixture) {
  // Dry (0.9) with probability 0.9, ice (0.05) with 0.1: the 5 % and 95 %
  // quantiles are 0.05 and 0.9. The interval score's expected minimum is
  // there; the old capped rule's is not: it prefers ignoring the ice (the
  // honest interval costs it 0.283, the point 0.9 costs 0.1).
  const std::vector<double> ys = {0.9, 0.05}, p = {0.9, 0.1};
  const double h = 0.01;
  const auto [l, u] = GridMinimum(ys, p, h, kIs);
  EXPECT_NEAR(l, 0.05, h);
  EXPECT_NEAR(u, 0.9, h);
  EXPECT_NEAR(Expected(ys, p, 0.05, 0.9, kOldCapped), 0.2833, 1e-4);
  EXPECT_NEAR(Expected(ys, p, 0.9, 0.9, kOldCapped), 0.1, 1e-12);
  const auto [ol, ou] = GridMinimum(ys, p, h, kOldCapped);
  EXPECT_GT(std::abs(ol - 0.05), 10 * h) << "the old rule's minimum " << ol << ", " << ou;
}

TEST(Score, ProperOnAContinuousMixture) {
  // 0.3 uniform on [0.1, 0.3] (snow) + 0.7 uniform on [0.6, 1.0] (wet to
  // dry): the 5 % quantile is 0.1 + 0.05 / 1.5 = 0.1333, the 95 % quantile
  // 0.6 + 0.4 (0.65 / 0.7) = 0.9714. The distribution as 4000 equally likely
  // quantiles (midpoints).
  const int m = 4000;
  std::vector<double> ys(m), p(m, 1.0 / m);
  for (int i = 0; i < m; ++i) {
    const double q = (i + 0.5) / m;
    ys[static_cast<std::size_t>(i)] = q < 0.3 ? 0.1 + 0.2 * q / 0.3 : 0.6 + 0.4 * (q - 0.3) / 0.7;
  }
  const double h = 0.01;
  const auto [l, u] = GridMinimum(ys, p, h, kIs);
  EXPECT_NEAR(l, 0.1333, h);
  EXPECT_NEAR(u, 0.9714, h);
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

// A job of n samples at 100 Hz on one segment of truth `mu`, every answer `a`.
JobResult Uniform(std::size_t n, double mu, const SampleRecord& a) {
  JobResult r;
  r.segments = {{0, static_cast<double>(n), "x", mu}};
  for (std::size_t i = 0; i < n; ++i) {
    SampleRecord x = a;
    x.t = 0.01 * static_cast<double>(i);
    x.true_mu = mu;
    x.utilisation = 0.9;
    r.samples.push_back(x);
  }
  return r;
}

TEST(Score, TheScoreAndItsPartsByHand) {
  // Truth 0.6. Half the time [0.5, 0.7] (IS 0.2), half the point 0.9 (IS
  // 20 x 0.3 = 6, all of it a miss below: the claim is above the truth); the
  // prior's IS is 2 everywhere. Interior samples weigh 0.01 s, the two ends
  // 0.005 s, so the halves weigh the same.
  JobResult r = Uniform(1000, 0.6, Answer(0.6, 0.5, 0.7));
  for (std::size_t i = 500; i < 1000; ++i) r.samples[i].mu = 0.9, r.samples[i].mu_lower.reset(), r.samples[i].mu_upper.reset();
  const JobMetrics m = Score(r);
  ASSERT_TRUE(m.interval_score && m.is_width && m.is_below && m.is_above);
  EXPECT_NEAR(*m.interval_score, 0.5 * 0.2 + 0.5 * 6.0, 1e-9);
  EXPECT_NEAR(*m.is_width, 0.1, 1e-9);
  EXPECT_NEAR(*m.is_below, 3.0, 1e-9);
  EXPECT_EQ(*m.is_above, 0.0);
  EXPECT_NEAR(m.score, 100.0 * (1.0 - 3.1 / 2.0), 1e-7);  // -55: worse than knowing nothing
  ASSERT_TRUE(m.mae && m.bound_above_truth);
  EXPECT_NEAR(*m.mae, 0.15, 1e-12);              // the converged points, counted per sample
  EXPECT_NEAR(*m.bound_above_truth, 0.5, 1e-9);  // the point 0.9 is its own lower end
}

TEST(Score, SamplesWeighTheirDuration) {
  // Half the gap to each neighbour: a log with a gap counts time, not rows.
  std::vector<SampleRecord> s(4, Failure());
  const double t[] = {0.0, 1.0, 1.5, 3.5};
  for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)].t = t[i];
  const auto w = SampleDurations(s);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.75);
  EXPECT_DOUBLE_EQ(w[2], 1.25);
  EXPECT_DOUBLE_EQ(w[3], 1.0);
  EXPECT_EQ(SampleDurations({Failure()}), std::vector<double>{1.0});
  // A pause of the log (100 s without a row): each side counts 1 s of it.
  std::vector<SampleRecord> p(3, Failure());
  p[1].t = 0.01;
  p[2].t = 100.01;
  const auto wp = SampleDurations(p);
  EXPECT_DOUBLE_EQ(wp[0], 0.005);
  EXPECT_DOUBLE_EQ(wp[1], 0.005 + C::kMaxHalfGapS);
  EXPECT_DOUBLE_EQ(wp[2], C::kMaxHalfGapS);
  // The same answers sampled twice as densely score the same.
  const JobResult a = Uniform(401, 0.4, Bound(0.2));
  JobResult b = Uniform(801, 0.4, Bound(0.2));
  for (std::size_t i = 0; i < b.samples.size(); ++i) b.samples[i].t = 0.005 * static_cast<double>(i);
  EXPECT_NEAR(Score(a).score, Score(b).score, 1e-9);
}

TEST(Score, NoWeightDependsOnTheTruthsUtilisation) {
  // The same answers with the utilisation unknown, or anything else: the
  // same score (the old rule split the samples by it).
  const Dataset ds = Simulated("chicane", {"dry", "snow"}, RoadMode::kConcat, 2);
  JobResult r = RunSynthetic(ds, kFL, Policies().at("honest_oracle"));
  const double before = Score(r).score;
  for (auto& x : r.samples) x.utilisation = NAN, x.near_limit = NAN;
  EXPECT_DOUBLE_EQ(Score(r).score, before);
  for (auto& x : r.samples) x.utilisation = 0.1;
  EXPECT_DOUBLE_EQ(Score(r).score, before);
}

TEST(Score, NoDataChangesTheScoreByTheSamplesShareTimesTheirSkill) {
  // A real estimator's answers; k of them replaced by no_data. The score
  // moves by exactly (their share of the job's duration) x (their own skill),
  // computed here from the interval score of each sample.
  const Dataset ds = Simulated("chicane", {"wet", "ice"}, RoadMode::kConcat, 3);
  const JobResult base = RunSynthetic(ds, kFL, [](std::size_t i, double mu, double u) {
    // An estimator with errors and intervals of its own: off by 0.05 with a
    // width of 0.2 where observable, a bound of 0.8 x what the data showed
    // elsewhere, and a stretch of points that are wrong.
    if (i % 997 < 40) return Answer(mu + 0.3);
    return Observable(u) ? Answer(mu + 0.05, mu - 0.05, mu + 0.15) : Bound(0.8 * u * mu);
  });
  const JobMetrics m0 = Score(base);
  std::size_t known = 0;
  for (const auto& x : base.samples) known += !std::isnan(x.true_mu);
  ASSERT_EQ(m0.samples, known);
  const auto w = SampleDurations(base.samples);
  double total = 0;
  for (std::size_t i = 0; i < w.size(); ++i) total += std::isnan(base.samples[i].true_mu) ? 0.0 : w[i];  // the scored time
  for (const std::size_t stride : {std::size_t{7}, std::size_t{101}, std::size_t{2000}}) {
    JobResult r = base;
    double share = 0, is = 0, prior = 0;
    for (std::size_t i = 0; i < r.samples.size(); i += stride) {
      const SampleRecord x = r.samples[i];
      if (std::isnan(x.true_mu)) continue;
      const PredictiveInterval iv = IntervalOf(x);
      is += w[i] * IntervalScore(iv.lower, iv.upper, x.true_mu);
      prior += w[i] * IntervalScore(0.0, 2.0, x.true_mu);
      share += w[i] / total;
      r.samples[i] = Failure();
      r.samples[i].status = MuStatus::kNoData;
      r.samples[i].t = x.t;
      r.samples[i].true_mu = x.true_mu;
      r.samples[i].utilisation = x.utilisation;
    }
    const double skill = 100.0 * (1.0 - is / prior);
    EXPECT_NEAR(Score(r).score, m0.score - share * skill, 1e-9) << stride;
  }
}

TEST(Score, ANarrowRightAnswerBelowTheLimitBeatsABound) {
  // Below 0.6 utilisation the old rule charged a right answer's width; here
  // a right answer of width 0.15 beats the bound the data shows.
  const double mu = 0.8, util = 0.4;
  JobResult answer = Uniform(500, mu, Answer(mu, mu - 0.05, mu + 0.10));
  JobResult bound = Uniform(500, mu, Bound(util * mu));
  for (JobResult* r : {&answer, &bound})
    for (auto& x : r->samples) x.utilisation = util;
  EXPECT_GT(Score(answer).score, Score(bound).score);
  EXPECT_NEAR(Score(answer).score, 100.0 * (1 - 0.15 / 2), 1e-9);
  EXPECT_NEAR(Score(bound).score, 100.0 * (1 - (2 - util * mu) / 2), 1e-9);
}

TEST(Score, RoadClassProbabilityScore) {
  // Certainty in the right class: 0; in the farthest: 1; the prior [0, 2]
  // on an ice road: the cumulative errors of a uniform over [0, 2].
  EXPECT_DOUBLE_EQ(RankedProbabilityScore({1, 0, 0, 0}, 0), 0.0);
  EXPECT_DOUBLE_EQ(RankedProbabilityScore({1, 0, 0, 0}, 3), 1.0);
  EXPECT_NEAR(RankedProbabilityScore({0, 1, 0, 0}, 0), 1.0 / 3.0, 1e-12);
  const auto p = ClassProbabilities(0.0, 2.0);
  EXPECT_NEAR(p[3], 0.06, 1e-12);   // ice [0, 0.12)
  EXPECT_NEAR(p[2], 0.14, 1e-12);   // snow [0.12, 0.4)
  EXPECT_NEAR(p[1], 0.175, 1e-12);  // wet [0.4, 0.75)
  EXPECT_NEAR(p[0], 0.625, 1e-12);  // dry [0.75, 2]
  const auto point = ClassProbabilities(0.5, 0.5);
  EXPECT_EQ(point[1], 1.0);
}

TEST(Score, FailuresScoreThePrior) {
  const Dataset ds = Simulated("chicane", {"dry"}, RoadMode::kSingle, 1, {{"duration_s", 10}});
  const JobMetrics diverged = Score(RunSynthetic(ds, kFL, Policies().at("always_diverged")));
  const JobMetrics bound = Score(RunSynthetic(ds, kFL, Policies().at("bound_only")));
  EXPECT_DOUBLE_EQ(diverged.failed, 1.0);
  EXPECT_DOUBLE_EQ(bound.failed, 0.0);
  EXPECT_DOUBLE_EQ(diverged.score, 0.0);
  EXPECT_LT(diverged.score, bound.score);
}

// An estimator that never estimates: the model-free bound max |F| / Fz over
// its last 2000 samples, as `lower_bound`, at every sample. Test code: the
// test process registers it, the project does not.
class BoundOnly : public MuEstimator {
 public:
  void Reset() override { q_.clear(); }
  MuEstimate Update(const TireSample& s) override {
    MuEstimate e;
    const double use = std::hypot(s.fx_n, s.fy_n) / s.fz_n;
    if (std::isfinite(use) && s.fz_n > 0) q_.push_back(use);
    if (q_.size() > 2000) q_.pop_front();
    if (q_.empty()) return e;
    e.status = MuStatus::kLowerBound;
    e.mu_lower = *std::max_element(q_.begin(), q_.end());
    e.samples_used = q_.size();
    return e;
  }

 private:
  std::deque<double> q_;
};

TEST(Score, ABoundOnlyEstimatorRanksBelowTheEstimatorsThatEstimate) {
  // The paper's protocol on the force sources a car has. Every built-in row
  // whose converged answers have an MAE of at most 0.05 on at least 20 % of
  // the time must score above the bound-only estimator of the same forces
  // (under score 2.0 it ranked 2nd of 7 on linear_kf forces elsewhere).
  if (!FindEstimator("test_bound_only")) {
    EstimatorInfo info;
    info.name = "test_bound_only";
    info.description = "test only";
    info.kind = "online";
    info.options = [] { return nlohmann::ordered_json::object(); };
    info.create = [](const OptionMap&) -> std::unique_ptr<MuEstimator> { return std::make_unique<BoundOnly>(); };
    RegisterEstimator(std::move(info));
  }
  Suite suite = LoadSuite("paper");
  suite.forces = {"linear_kf", "ekf", "ukf"};
  // The seed's run (instance 0) on its front-left wheel: the protocol as the paper ran it.
  suite.datasets.resize(1);
  suite.wheels = {"fl"};
  suite.estimators.push_back({"test_bound_only", "test_bound_only", {}});
  const auto results = BuildResults(suite, RunSuite(suite, {.jobs = 2}), 0, 1);
  const std::vector<RankRow> rows = Rank(results);
  std::map<std::string, double> bound;
  for (const auto& r : rows)
    if (r.estimator == "test_bound_only") bound[r.force] = *r.score.value();
  ASSERT_EQ(bound.size(), 3u);
  int compared = 0;
  double best_bound = -INFINITY;
  for (const auto& [force, score] : bound) best_bound = std::max(best_bound, score);
  for (const auto& r : rows) {
    if (r.estimator == "test_bound_only" || !r.mae.value() || *r.mae.value() > 0.05 || *r.availability.value() < 0.2) continue;
    ++compared;
    // The vehicle-level estimators (force `sensors`) against the best bound of the three sources.
    EXPECT_GT(*r.score.value(), bound.count(r.force) ? bound.at(r.force) : best_bound) << r.estimator << " on " << r.force;
    ::testing::Test::RecordProperty(r.estimator + "." + r.force, std::to_string(*r.score.value()));
  }
  for (const auto& [force, score] : bound) ::testing::Test::RecordProperty("bound_only." + force, std::to_string(score));
  EXPECT_GE(compared, 20);  // most rows on ekf and ukf qualify
}

}  // namespace
}  // namespace mubench
