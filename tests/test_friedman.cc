// Friedman, Iman-Davenport and Nemenyi (benchmarks/harness/friedman.h)
// against published tables, and `mubench compare` (compare.h) on a fixture
// whose win rates are known.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "benchmarks/harness/compare.h"
#include "benchmarks/harness/friedman.h"
#include "core/error.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;

TEST(Friedman, FDistributionTailMatchesTables) {
  // Upper 5 % points of F (any statistics table): F(2, 10) 4.103, F(3, 39) 2.845, F(8, 216) 1.984; 1 % F(5, 20) 4.103.
  EXPECT_NEAR(FUpperTail(4.1028, 2, 10), 0.05, 1e-4);
  EXPECT_NEAR(FUpperTail(2.845, 3, 39), 0.05, 2e-4);
  EXPECT_NEAR(FUpperTail(4.1027, 5, 20), 0.01, 1e-4);
  // d1 = 2: P(F > f) = (1 + 2f/d2)^(-d2/2) in closed form.
  for (double f : {0.3, 1.0, 2.5, 7.0}) EXPECT_NEAR(FUpperTail(f, 2, 12), std::pow(1 + 2 * f / 12, -6.0), 1e-12) << f;
  EXPECT_DOUBLE_EQ(FUpperTail(0, 3, 9), 1.0);
  // The incomplete beta at a = b = 1 is the identity.
  EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, 0.37), 0.37, 1e-14);
}

TEST(Friedman, NemenyiMatchesDemsarsTable) {
  // Demsar (2006), Table 5(a), alpha 0.05, k = 2..10.
  const double table[] = {1.960, 2.343, 2.569, 2.728, 2.850, 2.949, 3.031, 3.102, 3.164};
  for (std::size_t k = 2; k <= 10; ++k) EXPECT_NEAR(NemenyiQ(k), table[k - 2], 1.5e-3) << "k " << k;
  // The range of 2 normals is sqrt(2) |Z|: q = 1.95996 exactly.
  EXPECT_NEAR(NemenyiQ(2), 1.959964, 1e-5);
  // k = 9 rows over N = 28 blocks: CD = 3.102 sqrt(90 / 168) = 2.27.
  EXPECT_NEAR(NemenyiCriticalDifference(9, 28), 2.27, 0.005);
}

TEST(Friedman, StatisticByHand) {
  // Four blocks, one row always first, another always last: mean ranks 1, 2, 3;
  // chi^2 = 12 x 4 / (3 x 4) (1 + 4 + 9 - 12) = 8, its largest value for N = 4.
  const std::vector<std::vector<double>> v = {{9, 5, 1}, {8, 6, 2}, {7, 4, 3}, {9, 8, 7}};
  const FriedmanResult r = Friedman(v);
  EXPECT_EQ(r.k, 3u);
  EXPECT_EQ(r.n, 4u);
  EXPECT_DOUBLE_EQ(r.mean_rank[0], 1.0);
  EXPECT_DOUBLE_EQ(r.mean_rank[2], 3.0);
  EXPECT_NEAR(r.chi2, 8.0, 1e-12);
  EXPECT_LT(r.p, 1e-6);
  // Demsar's worked example: k = 4, N = 14, chi^2_F = 9.28 gives F_F = 3.69 on (3, 39).
  const double chi2 = 9.28, n = 14, k = 4;
  EXPECT_NEAR((n - 1) * chi2 / (n * (k - 1) - chi2), 3.69, 0.005);
  // Every block tied: nothing differs.
  const FriedmanResult t = Friedman({{1, 1}, {2, 2}, {3, 3}});
  EXPECT_DOUBLE_EQ(t.mean_rank[0], 1.5);
  EXPECT_DOUBLE_EQ(t.p, 1.0);
}

J Job(const std::string& est, const std::string& force, int block, double score) {
  return {{"dataset", fmt::format("d#{}", block)}, {"instance_of", "d"}, {"instance", block}, {"force", force}, {"estimator", est},
          {"wheel", "fl"},  {"score", score}};
}

TEST(Compare, ReproducesKnownWinRates) {
  // Ten jobs. a beats b on 7, ties 1, loses 2; c loses to both everywhere;
  // d ran 6 jobs only (left out of Friedman); "<x>,y" is a hostile label on
  // another force source.
  J r;
  r["jobs"] = J::array();
  for (int i = 0; i < 10; ++i) {
    const double b = 50;
    const double a = i < 7 ? 60 : i == 7 ? 50 : 40;
    r["jobs"].push_back(Job("a", "ukf", i, a));
    r["jobs"].push_back(Job("b", "ukf", i, b));
    r["jobs"].push_back(Job("c", "ukf", i, 10 + i));
    if (i < 6) r["jobs"].push_back(Job("d", "ukf", i, 99));
    r["jobs"].push_back(Job("<x>,y", "truth", i, i));
    r["jobs"].push_back(Job("a", "truth", i, 100 - i));
  }
  const auto c = CompareRows(r, "");
  ASSERT_EQ(c.size(), 2u);
  const ForceComparison& u = c[0];
  EXPECT_EQ(u.force, "ukf");
  ASSERT_EQ(u.rows.size(), 4u);
  // a (mean rank 1.3) before b (1.7), then c; d is left out.
  EXPECT_EQ(u.rows[0], "a");
  EXPECT_EQ(u.rows[1], "b");
  EXPECT_EQ(u.rows[2], "c");
  EXPECT_EQ(u.rows[3], "d");
  ASSERT_EQ(u.left_out.size(), 1u);
  EXPECT_EQ(u.left_out[0], "d: 6 of 10 jobs");
  EXPECT_EQ(u.blocks, 10u);
  EXPECT_NEAR(u.mean_rank[0], (7 * 1 + 1 * 1.5 + 2 * 2) / 10.0, 1e-12);
  EXPECT_EQ(u.win[0][1].wins, 7u);
  EXPECT_EQ(u.win[0][1].ties, 1u);
  EXPECT_EQ(u.win[0][1].n, 10u);
  EXPECT_DOUBLE_EQ(u.win[0][1].share(), 0.7);
  EXPECT_DOUBLE_EQ(u.win[1][0].share(), 0.2);
  EXPECT_DOUBLE_EQ(u.win[0][2].share(), 1.0);
  EXPECT_EQ(u.win[3][0].n, 6u);  // d against a: their 6 common jobs
  EXPECT_DOUBLE_EQ(u.win[3][0].share(), 1.0);
  EXPECT_NEAR(u.critical_difference, 2.343 * std::sqrt(3.0 * 4 / (6.0 * 10)), 2e-3);
  // The control is the best by mean rank; c loses all 10 to it: exact p 2/1024, Holm over 3 tests.
  EXPECT_EQ(u.control, "a");
  ASSERT_EQ(u.against_control.size(), 3u);
  EXPECT_EQ(u.against_control[1].row, "c");
  EXPECT_EQ(u.against_control[1].losses, 10u);
  EXPECT_NEAR(u.against_control[1].p, 2.0 / 1024, 1e-12);
  EXPECT_NEAR(u.against_control[1].p_holm, 3 * 2.0 / 1024, 1e-12);
  // A named control applies where it exists; one that exists nowhere is an error.
  EXPECT_EQ(CompareRows(r, "b")[0].control, "b");
  EXPECT_EQ(CompareRows(r, "b")[1].control, "");
  EXPECT_THROW(CompareRows(r, "zzz"), InputError);
  // The files: the csv row, the labels escaped in the SVGs and markdown.
  const std::string csv = WinRateCsv(c);
  EXPECT_NE(csv.find("ukf,a,b,7,1,10,0.700000\n"), std::string::npos);
  EXPECT_NE(csv.find("truth,\"<x>,y\",a,0,0,10,0.000000\n"), std::string::npos);
  for (const std::string& svg : {WinRateSvg(c), CriticalDifferenceSvg(c)}) {
    EXPECT_EQ(svg.find("<x>"), std::string::npos);
    EXPECT_NE(svg.find("&lt;x&gt;,y"), std::string::npos);
  }
  const std::string md = CompareMarkdown(c, "fixture");
  EXPECT_NE(md.find("&lt;x&gt;,y"), std::string::npos);
  EXPECT_NE(md.find("Left out of the Friedman test (fewer jobs than the others): d: 6 of 10 jobs."), std::string::npos);
}

}  // namespace
}  // namespace mubench
