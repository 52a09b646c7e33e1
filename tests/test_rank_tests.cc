// The statistics of the rank groups (benchmarks/harness/rank_tests.h) against
// values counted by hand, and the ranking's use of them (ranking.h).
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "benchmarks/harness/rank_tests.h"
#include "benchmarks/harness/ranking.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

TEST(Wilcoxon, ExactTailsByHand) {
  // Six positive differences: only the all-positive sign pattern of 2^6 is
  // as extreme on that side; two-sided p = 2 / 64.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 2, 3, 4, 5, 6}), 2.0 / 64.0);
  // {1, 2, 3, -4, 5}: W+ = 11 of 15; P(W+ >= 11) = 7 / 32 (the subsets of
  // 1..5 whose complement sums to at most 4), so p = 14 / 32.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 2, 3, -4, 5}), 14.0 / 32.0);
  // Four tied |d| (mid-rank 2.5 each), three positive: P(k >= 3) = 5 / 16.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({1, 1, 1, -1}), 10.0 / 16.0);
  // Zeros are dropped; nothing left: p = 1.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({0, 0, 1e-12}), 1.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({0, 1, 2, 3, 4, 5, 6}), 2.0 / 64.0);
  // Symmetric about 0: p = 1.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankP({-1, 1}), 1.0);
}

TEST(Wilcoxon, NormalApproximationBeyondFifty) {
  // 60 differences, 30 of each sign with alternating magnitude: p near 1;
  // all positive: p near 2 Phi(-z) with z = (915 - 0.5) / sqrt(18605).
  std::vector<double> mixed, pos;
  for (int i = 1; i <= 60; ++i) mixed.push_back(i % 2 ? i : -i), pos.push_back(i);
  EXPECT_GT(WilcoxonSignedRankP(mixed), 0.8);
  const double z = (915.0 - 0.5) / std::sqrt(60.0 * 61 * 121 / 24);
  EXPECT_NEAR(WilcoxonSignedRankP(pos), std::erfc(z / std::sqrt(2.0)), 1e-12);
  // At 50 differences the exact p and the normal approximation agree.
  std::vector<double> a;
  for (int i = 1; i <= 50; ++i) a.push_back(i % 3 ? i : -i);
  const double exact = WilcoxonSignedRankP(a), normal = WilcoxonSignedRankP(a, 1e-9, 0);
  EXPECT_NEAR(exact, normal, 0.1 * exact);
  EXPECT_LT(exact, 0.05);
}

TEST(Holm, StepDownByHand) {
  const auto adj = HolmAdjust({0.01, 0.04, 0.03});
  EXPECT_DOUBLE_EQ(adj[0], 0.03);  // 3 x 0.01
  EXPECT_DOUBLE_EQ(adj[2], 0.06);  // 2 x 0.03
  EXPECT_DOUBLE_EQ(adj[1], 0.06);  // 1 x 0.04, raised to the running maximum
  EXPECT_EQ(HolmAdjust({0.6, 0.7}), (std::vector<double>{1.0, 1.0}));
}

TEST(CompactLetters, BeyondTwentySixGroupsNamesStayUnambiguous) {
  // 60 items, every pair different: 60 groups, a-z, A-Z, then {53}...
  std::vector<std::pair<std::size_t, std::size_t>> all;
  for (std::size_t i = 0; i < 60; ++i)
    for (std::size_t j = i + 1; j < 60; ++j) all.push_back({i, j});
  const auto letters = CompactLetters(60, all);
  EXPECT_EQ(letters[0], "a");
  EXPECT_EQ(letters[25], "z");
  EXPECT_EQ(letters[26], "A");
  EXPECT_EQ(letters[51], "Z");
  EXPECT_EQ(letters[52], "{53}");
  EXPECT_EQ(letters[59], "{60}");
  const auto groups = CompactLetterGroups(60, all);
  for (std::size_t k = 0; k < 60; ++k) EXPECT_EQ(groups[k], std::vector<std::size_t>{k});
}

TEST(CompactLetters, InsertAndAbsorb) {
  EXPECT_EQ(CompactLetters(3, {}), (std::vector<std::string>{"a", "a", "a"}));
  // 0 and 2 differ, 1 is like both.
  EXPECT_EQ(CompactLetters(3, {{0, 2}}), (std::vector<std::string>{"a", "ab", "b"}));
  // The top row differs from every other one; the others are alike.
  EXPECT_EQ(CompactLetters(4, {{0, 1}, {0, 2}, {0, 3}}), (std::vector<std::string>{"a", "b", "b", "b"}));
  // A chain: 0 ~ 1 ~ 2 ~ 3 with 0 != 2, 1 != 3, 0 != 3.
  EXPECT_EQ(CompactLetters(4, {{0, 2}, {1, 3}, {0, 3}}), (std::vector<std::string>{"a", "ab", "bc", "c"}));
  // Every pair differs.
  EXPECT_EQ(CompactLetters(3, {{0, 1}, {0, 2}, {1, 2}}), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(HierarchicalBootstrap, DeterministicAndNested) {
  std::vector<NestedValue> same = {{"d1", "0", "fl", 5}, {"d1", "0", "rl", 5}, {"d2", "0", "fl", 5}};
  const auto ci = HierarchicalBootstrapCi(same);
  EXPECT_DOUBLE_EQ(ci.first, 5.0);
  EXPECT_DOUBLE_EQ(ci.second, 5.0);
  std::vector<NestedValue> v;
  for (int d = 0; d < 5; ++d)
    for (int i = 0; i < 4; ++i)
      for (const char* w : {"fl", "rl"}) v.push_back({fmt::format("d{}", d), fmt::format("{}", i), w, 10.0 * d + i});
  const auto a = HierarchicalBootstrapCi(v), b = HierarchicalBootstrapCi(v);
  EXPECT_EQ(a, b);  // seeded: the same inputs, the same interval
  EXPECT_LT(a.first, 21.5);
  EXPECT_GT(a.second, 21.5);  // the mean, 20 + 1.5
  // The spread between datasets dominates: the interval is wide (resampling
  // datasets), not the width of the within-dataset spread.
  EXPECT_GT(a.second - a.first, 10.0);
  EXPECT_TRUE(std::isnan(HierarchicalBootstrapCi({}).first));
}

// A results object with rows given as (estimator, dataset, wheel, score).
J Results(const std::vector<std::tuple<std::string, std::string, std::string, double>>& jobs) {
  J r;
  r["jobs"] = J::array();
  for (const auto& [e, d, w, s] : jobs)
    r["jobs"].push_back({{"dataset", d}, {"force", "ukf"}, {"estimator", e}, {"wheel", w}, {"score", s}, {"answers_hash", fmt::format("{}{}{}", e, d, w)}});
  return r;
}

TEST(Ranking, SkippingTheHardJobsDoesNotRaiseARank) {
  // c beats b on every job both ran, but c also ran a hard job (-300) that
  // b skipped: by their own means b (76.5) would rank above c (65.1). The
  // ranking uses the jobs every row ran, so c stays ahead; n says who ran more.
  std::vector<std::tuple<std::string, std::string, std::string, double>> jobs;
  for (int i = 0; i < 12; ++i) {
    jobs.push_back({"a", fmt::format("easy{}", i), "fl", 70.0 + i});
    jobs.push_back({"b", fmt::format("easy{}", i), "fl", 71.0 + i});
    jobs.push_back({"c", fmt::format("easy{}", i), "fl", 90.0 + i});
  }
  jobs.push_back({"a", "hard", "fl", -50.0});
  jobs.push_back({"c", "hard", "fl", -300.0});
  const auto rows = Rank(Results(jobs));
  ASSERT_EQ(rows.size(), 3u);
  // The common jobs rank them: c, b, a; c's own mean includes the hard job.
  EXPECT_EQ(rows[0].estimator, "c");
  EXPECT_LT(*rows[0].score.value(), *rows[1].score.value());
  EXPECT_EQ(rows[1].estimator, "b");
  EXPECT_EQ(rows[2].estimator, "a");
  EXPECT_EQ(rows[1].n_jobs, 12u);
  EXPECT_EQ(rows[2].n_jobs, 13u);
  // c-b and b-a: 12 paired jobs all one way, p = 2 / 4096; c-a: 13 jobs, the
  // hard one the other way, p = 2 x 80 / 8192 (counted by hand); Holm over 3:
  // every pair separated.
  EXPECT_EQ(rows[0].rank_group, "a");
  EXPECT_EQ(rows[1].rank_group, "b");
  EXPECT_EQ(rows[2].rank_group, "c");
}

TEST(Ranking, FewJobsSeparateNothingAndTwinsAreTheSameAnswers) {
  // Three jobs per row: the exact test cannot go below 2 / 8 = 0.25, so no
  // pair separates, however far apart the scores are.
  std::vector<std::tuple<std::string, std::string, std::string, double>> jobs;
  for (int i = 0; i < 3; ++i) {
    jobs.push_back({"good", fmt::format("d{}", i), "fl", 90.0});
    jobs.push_back({"bad", fmt::format("d{}", i), "fl", 10.0});
  }
  J r = Results(jobs);
  // A second label whose every job has the same answers as `good`.
  for (int i = 0; i < 3; ++i)
    r["jobs"].push_back({{"dataset", fmt::format("d{}", i)}, {"force", "ukf"}, {"estimator", "good-again"}, {"wheel", "fl"}, {"score", 90.0},
                         {"answers_hash", fmt::format("goodd{}fl", i)}});
  const auto rows = Rank(r);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) EXPECT_EQ(row.rank_group, "a") << row.estimator;
  EXPECT_EQ(rows[0].estimator, "good");
  EXPECT_EQ(rows[1].estimator, "good-again");
  EXPECT_EQ(rows[1].same_answers_as, "good");
  EXPECT_EQ(rows[2].same_answers_as, "");
  const J js = RowsJson(rows);
  EXPECT_EQ(js[1]["same_answers_as"], "good");
  EXPECT_TRUE(js[2]["same_answers_as"].is_null());
  EXPECT_EQ(js[0]["n_jobs"], 3);
}

TEST(KendallTau, ByHandWithTies) {
  // The same order: 1; reversed: -1.
  EXPECT_DOUBLE_EQ(KendallTauB({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(KendallTauB({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // One swap of four: 5 concordant, 1 discordant of 6 pairs: 4/6.
  EXPECT_NEAR(KendallTauB({1, 2, 3, 4}, {1, 3, 2, 4}), 4.0 / 6.0, 1e-15);
  // A tie in y: pairs (0,1) tied in y only; the other 5 concordant:
  // 5 / sqrt(6 x 5).
  EXPECT_NEAR(KendallTauB({1, 2, 3, 4}, {1, 1, 3, 4}), 5.0 / std::sqrt(30.0), 1e-15);
  // A pair tied on both sides counts in neither: x ties (0,1), y ties (0,1):
  // 5 concordant / sqrt(5 x 5) = 1.
  EXPECT_DOUBLE_EQ(KendallTauB({1, 1, 3, 4}, {2, 2, 3, 4}), 1.0);
  EXPECT_TRUE(std::isnan(KendallTauB({1}, {1})));
  EXPECT_TRUE(std::isnan(KendallTauB({1, 1, 1}, {1, 2, 3})));
}

TEST(Ranking, StabilityBetweenEvenAndOddInstances) {
  // Three rows over four instances: on the even ones a > b > c, on the odd
  // ones a > c > b: 2 of 3 pairs concordant, tau 1/3; rounding to 0.1 ties
  // rows closer than that.
  J r;
  r["jobs"] = J::array();
  auto add = [&](const std::string& e, int instance, double score) {
    r["jobs"].push_back({{"dataset", fmt::format("x#{}", instance)}, {"instance_of", "x"}, {"instance", instance}, {"force", "ukf"},
                         {"estimator", e}, {"wheel", "fl"}, {"score", score}});
  };
  for (int k = 0; k < 4; ++k) {
    add("a", k, 90);
    add("b", k, k % 2 ? 40 : 60);
    add("c", k, k % 2 ? 50 : 45);
  }
  const SplitHalfStability st = StabilityOf(r);
  EXPECT_EQ(st.rows, 3u);
  EXPECT_NEAR(st.tau_all, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(st.tau.at(ForceTable::kProduction), 1.0 / 3.0, 1e-15);
  // b and c 0.04 apart on the odd instances: a tie at the leaderboard's precision.
  for (auto& j : r["jobs"])
    if (j["instance"].get<int>() % 2 && j["estimator"] == "c") j["score"] = 40.04;
  EXPECT_NEAR(StabilityOf(r).tau_all, 2.0 / std::sqrt(6.0), 1e-15);  // 2 concordant, 1 tied in one half: 2 / sqrt(3 x 2)
  // An instance that is not a whole number from 0 is skipped, not indexed.
  J odd = r;
  odd["jobs"].push_back({{"dataset", "x#bad"}, {"instance_of", "x"}, {"instance", -3}, {"force", "ukf"}, {"estimator", "a"}, {"wheel", "fl"}, {"score", 1.0}});
  odd["jobs"].push_back({{"dataset", "x#big"}, {"instance_of", "x"}, {"instance", 1e30}, {"force", "ukf"}, {"estimator", "a"}, {"wheel", "fl"}, {"score", 1.0}});
  EXPECT_EQ(StabilityOf(odd).rows, 3u);
  // Without instances there is nothing to split.
  J none;
  none["jobs"] = J::array({{{"dataset", "d"}, {"force", "ukf"}, {"estimator", "a"}, {"wheel", "fl"}, {"score", 1.0}}});
  EXPECT_EQ(StabilityOf(none).rows, 0u);
  EXPECT_TRUE(std::isnan(StabilityOf(none).tau_all));
}

TEST(Ranking, PerDatasetRankingUsesItsOwnJobs) {
  // Two entries: a wins on the first, b on the second.
  std::vector<std::tuple<std::string, std::string, std::string, double>> jobs;
  for (int i = 0; i < 3; ++i) {
    jobs.push_back({"a", fmt::format("one#{}", i), "fl", 80.0});
    jobs.push_back({"b", fmt::format("one#{}", i), "fl", 70.0});
    jobs.push_back({"a", fmt::format("two#{}", i), "fl", 10.0});
    jobs.push_back({"b", fmt::format("two#{}", i), "fl", 20.0});
  }
  J r = Results(jobs);
  for (auto& j : r["jobs"]) j["instance_of"] = j["dataset"].get<std::string>().substr(0, 3);
  const auto one = Rank(r, [](const J& j) { return EntryOf(j) == "one"; });
  const auto two = Rank(r, [](const J& j) { return EntryOf(j) == "two"; });
  ASSERT_EQ(one.size(), 2u);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(one[0].estimator, "a");
  EXPECT_EQ(two[0].estimator, "b");
  EXPECT_EQ(one[0].n_jobs, 3u);
}

}  // namespace
}  // namespace mubench
