// Cross-tire conformance (docs/estimators.md): on tire families the
// excitation test was not derived on, no estimator reports a `converged`
// number more than 0.15 off, or with the truth outside its interval, where the
// tire stayed below 0.6 of its grip over the window. The built-in suite
// `tires-quick` (the CI subset of `tires`) runs it: the default Magic Formula,
// TMeasy and a peaky Magic Formula on the midsize car, a chicane on a dry road
// (about 4 m/s^2, half the grip) and a circle ramp to the limit on a wet road,
// truth and measured forces.
#include <string>

#include <gtest/gtest.h>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"

namespace mubench {
namespace {

TEST(CrossTire, NoConfidentWrongNumberBelowSixtyPercentOfTheGrip) {
  const Suite suite = LoadSuite("tires-quick");
  RunOptions o;
  o.jobs = 2;
  const auto results = RunSuite(suite, o);
  ASSERT_FALSE(results.empty());
  std::size_t near = 0, windows = 0, covered = 0;
  for (const auto& r : results) {
    const JobMetrics m = Score(r);
    const std::string job = r.estimator + " on " + r.force + ", " + r.dataset + " " + r.wheel;
    EXPECT_EQ(m.conformance.low_wrong, 0u) << job;
    EXPECT_EQ(m.conformance.low_uncovered, 0u) << job;
    near += m.conformance.near_answers;
    windows += m.windows;
    if (m.coverage) covered += static_cast<std::size_t>(*m.coverage * static_cast<double>(m.windows) + 0.5);
    // The dry chicane leaves the tire near half its grip: nothing to claim there.
    if (r.dataset.find("chicane") != std::string::npos) {
      EXPECT_EQ(m.availability, 0.0) << job;
    }
  }
  // Not vacuous: near the limit (the circles) the estimators do answer.
  EXPECT_GT(near, 5000u);  // 8748 measured (over 10,000 before the claim guard withdrew wide intervals and claims below their spans' bounds)
  EXPECT_GT(windows, 10u);  // 14 measured (21 before the claim guard: intervals wider than 0.2 no longer count as converged)
  ::testing::Test::RecordProperty("windows", std::to_string(windows));
  ::testing::Test::RecordProperty("covered", std::to_string(covered));
}

}  // namespace
}  // namespace mubench
