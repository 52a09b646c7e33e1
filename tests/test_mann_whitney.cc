// The Mann-Whitney U test against values worked out by hand and against its
// own normal approximation.
#include <gtest/gtest.h>

#include <random>

#include "benchmarks/harness/mann_whitney.h"

namespace mubench {
namespace {

TEST(MannWhitney, ExactTailsByHand) {
  // All of y above all of x: U = 9, one ordering of C(6, 3) = 20.
  EXPECT_NEAR(MannWhitneyGreaterP({1, 2, 3}, {4, 5, 6}), 1.0 / 20, 1e-12);
  // All of y below: every ordering has U >= 0.
  EXPECT_NEAR(MannWhitneyGreaterP({4, 5, 6}, {1, 2, 3}), 1.0, 1e-12);
  // 5 against 5, separated: 1 / C(10, 5) = 1/252.
  EXPECT_NEAR(MannWhitneyGreaterP({1, 2, 3, 4, 5}, {6, 7, 8, 9, 10}), 1.0 / 252, 1e-12);
  // x = {1, 3}, y = {2, 4}: U = 3 (2 > 1, 4 > 1, 4 > 3); orderings with U >= 3: U in {3, 4}, 2 of 6.
  EXPECT_NEAR(MannWhitneyGreaterP({1, 3}, {2, 4}), 2.0 / 6, 1e-12);
  EXPECT_EQ(MannWhitneyGreaterP({}, {1.0}), 1.0);
}

TEST(MannWhitney, ExactAgreesWithTheNormalApproximationForLargerSamples) {
  // 30 against 30 is exact; 31 against 30 switches to the approximation.
  // Both on the same shifted samples must tell the same story (within 0.02).
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (double shift : {0.0, 0.3, 0.8}) {
    std::vector<double> x, y;
    for (int i = 0; i < 30; ++i) x.push_back(g(rng)), y.push_back(g(rng) + shift);
    const double exact = MannWhitneyGreaterP(x, y);
    std::vector<double> x31 = x;
    x31.push_back(x.front() + 1e-9);  // nearly a copy: U scales, the tail barely moves
    const double approx = MannWhitneyGreaterP(x31, y);
    EXPECT_NEAR(exact, approx, 0.02) << "shift " << shift;
  }
}

TEST(MannWhitney, TiesUseMidRanks) {
  // Everything equal: U = mn/2 exactly at the centre; the approximation
  // (continuity-corrected, zero variance after the tie correction) says 1.
  EXPECT_EQ(MannWhitneyGreaterP({1, 1, 1}, {1, 1, 1}), 1.0);
  // Ties between but a clear shift: still significant.
  EXPECT_LT(MannWhitneyGreaterP({1, 1, 2, 2, 2, 3}, {5, 5, 6, 6, 7, 7}), 0.01);
}

}  // namespace
}  // namespace mubench
