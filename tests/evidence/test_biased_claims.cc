// The biased drives (suite `biased`, docs/estimators.md "The source's
// uncertainty"): on ekf forces of a drive with drifting sensor biases, the
// online estimators' fit check removes the wrong claims that the update law
// alone makes (measured on the drive and wheel where rls claimed wrongly
// without it: x1, second instance, front right).
#include <string>

#include <gtest/gtest.h>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"

namespace mubench {
namespace {

TEST(BiasedDrives, OnlineFitCheckRemovesTheWrongClaims) {
  Suite suite = LoadSuite("biased");
  // The first dataset's second instance: country-dry-wet-biased#1.
  ASSERT_GT(suite.datasets.size(), 1u);
  ASSERT_EQ(suite.datasets[1].label, "country-dry-wet-biased#1");
  suite.datasets = {suite.datasets[1]};
  suite.forces = {"ekf"};
  suite.wheels = {"fr"};
  suite.estimators = {{"rls", "rls", {}}, {"rls-no-fit-check", "rls", {{"fit_check", "false"}}}};
  const auto jobs = RunSuite(suite, {.jobs = 2});
  ASSERT_EQ(jobs.size(), 2u);
  std::size_t with = 0, without = 0;
  for (const auto& j : jobs) {
    const JobMetrics m = Score(j);
    (j.estimator == "rls" ? with : without) = m.wrong_claim_samples;
    ::testing::Test::RecordProperty(j.estimator + ".wrong_claim_samples", std::to_string(m.wrong_claim_samples));
  }
  EXPECT_GT(without, 0) << "the drive no longer shows the failure the check is for";
  EXPECT_EQ(with, 0);
}

}  // namespace
}  // namespace mubench
