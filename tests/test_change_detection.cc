// Road-change detection in the sliding-window adapter (estimators/sliding_window.h).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimators/registry.h"
#include "estimators/sliding_window.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::DugoffSweep;
using testing::SweepSpec;

// Excited Dugoff sweeps at `mu_a` then `mu_b`, `n` samples each (the sweep
// has a period of 400 samples, so every half second or so the tire passes
// its limit on both roads).
std::vector<TireSample> TwoRoads(double mu_a, double mu_b, int n, double noise_n = 0.0) {
  auto a = DugoffSweep({mu_a, n, 0.12, 1.0, noise_n, 0.0, 1});
  const auto b = DugoffSweep({mu_b, n, 0.12, 1.0, noise_n, n / 426.0, 2});
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Trace {
  std::vector<MuEstimate> e;
  std::vector<std::size_t> changes;
};

Trace TraceOf(const std::string& name, const OptionMap& options, const std::vector<TireSample>& s) {
  auto est = CreateEstimator(name, options);
  Trace r;
  for (std::size_t i = 0; i < s.size(); ++i) {
    r.e.push_back(est->Update(s[i]));
    if (r.e.back().road_change) r.changes.push_back(i);
  }
  return r;
}

TEST(ChangeDetection, FindsADropOfGripAndRefitsAtOnce) {
  // 3000 samples of wet, then ice: windows of 2000 with step 2000 put the
  // next fit at sample 4000, 1000 samples (2.3 s) after the change.
  const auto s = TwoRoads(0.6, 0.05, 3000);
  for (const char* name : {"lm", "exact", "lm_joint"}) {
    SCOPED_TRACE(name);
    const Trace r = TraceOf(name, {}, s);
    ASSERT_EQ(r.changes.size(), 1u);
    // The tire reaches ice's limit within a few samples of the change; the
    // test needs a few tens of samples to sum past its threshold.
    EXPECT_GE(r.changes[0], 3000u);
    EXPECT_LT(r.changes[0], 3000u + 100u);
    // The refit on the new road's samples alone comes within half a second.
    std::size_t right = 0;
    for (std::size_t i = 3000; i < s.size(); ++i)
      if (r.e[i].status == MuStatus::kConverged && std::abs(*r.e[i].mu - 0.05) < 0.01) {
        right = i;
        break;
      }
    ASSERT_GT(right, 0u);
    EXPECT_LT(right - 3000, 213u);
    // Without detection the wet number stands until the window has turned over.
    const Trace off = TraceOf(name, {{"change_detection", "false"}}, s);
    EXPECT_TRUE(off.changes.empty());
    EXPECT_EQ(off.e[3500].status, MuStatus::kConverged);
    EXPECT_NEAR(*off.e[3500].mu, 0.6, 0.01);
  }
}

TEST(ChangeDetection, FindsARiseOfGrip) {
  const auto s = TwoRoads(0.2, 0.9, 3000);
  const Trace r = TraceOf("lm", {}, s);
  ASSERT_EQ(r.changes.size(), 1u);
  EXPECT_GE(r.changes[0], 3000u);
  EXPECT_LT(r.changes[0], 3100u);
  // The snow estimate is withdrawn at once: no converged snow value after the detection.
  for (std::size_t i = r.changes[0]; i < s.size(); ++i)
    if (r.e[i].status == MuStatus::kConverged) {
      EXPECT_GT(*r.e[i].mu, 0.4) << i;
    }
}

TEST(ChangeDetection, QuietOnAUniformRoadWithNoise) {
  // 20 000 samples (47 s) of one road with 100 N of noise: no change.
  for (double mu : {0.9, 0.6, 0.2, 0.05}) {
    SCOPED_TRACE(mu);
    const auto s = DugoffSweep({mu, 20000, 0.12, 1.0, 100.0, 0.0, 7});
    const Trace r = TraceOf("lm", {}, s);
    EXPECT_TRUE(r.changes.empty()) << r.changes.size() << " changes, first at " << (r.changes.empty() ? 0 : r.changes[0]);
  }
}

TEST(ChangeDetection, MoreExcitationOnTheSameRoadAfterABoundIsNoChange) {
  // Linear-range driving (a bound only), then the same road driven to its
  // limit: more force than the bound's tire, which is no evidence of a change.
  auto s = DugoffSweep({0.9, 3000, testing::LinearAmplitude(0.9), 1.0, 0.0, 0.0, 1});
  const auto b = DugoffSweep({0.9, 3000, 0.12, 1.0, 0.0, 3000 / 426.0, 2});
  s.insert(s.end(), b.begin(), b.end());
  const Trace r = TraceOf("lm", {}, s);
  EXPECT_EQ(r.e[2999].status, MuStatus::kLowerBound);
  EXPECT_TRUE(r.changes.empty());
}

TEST(ChangeDetection, SeedBehaviourIsUnchangedWithoutIt) {
  // With change_detection off the adapter is the seed's: the same estimates
  // as with a threshold no sum can reach.
  const auto s = TwoRoads(0.6, 0.05, 3000, 50.0);
  const Trace off = TraceOf("lm", {{"change_detection", "false"}, {"excitation", "false"}}, s);
  const Trace never = TraceOf("lm", {{"change_threshold", "1e6"}, {"excitation", "false"}}, s);
  ASSERT_EQ(off.e.size(), never.e.size());
  for (std::size_t i = 0; i < off.e.size(); ++i) {
    ASSERT_EQ(off.e[i].status, never.e[i].status) << i;
    ASSERT_EQ(off.e[i].mu.has_value(), never.e[i].mu.has_value()) << i;
    if (off.e[i].mu) {
      ASSERT_EQ(*off.e[i].mu, *never.e[i].mu) << i;
    }
  }
}

TEST(ChangeDetection, ConfirmationRules) {
  MuEstimate wet;
  wet.status = MuStatus::kConverged;
  wet.mu = 0.6;
  wet.mu_lower = 0.55;
  wet.mu_upper = 0.65;
  MuEstimate wet2 = wet;
  wet2.mu = 0.55;
  EXPECT_FALSE(SlidingWindowEstimator::ConfirmsChange(wet, wet2));  // same class: a revision
  MuEstimate ice = wet;
  ice.mu = 0.05;
  ice.mu_lower = 0.04;
  ice.mu_upper = 0.06;
  EXPECT_TRUE(SlidingWindowEstimator::ConfirmsChange(wet, ice));
  MuEstimate bound;
  bound.status = MuStatus::kLowerBound;
  bound.mu_lower = 0.4;
  EXPECT_TRUE(SlidingWindowEstimator::ConfirmsChange(wet, bound));  // withdrawn: the class is no longer known
  EXPECT_TRUE(SlidingWindowEstimator::ConfirmsChange(bound, ice));   // below the bound
  MuEstimate bound2 = bound;
  bound2.mu_lower = 0.35;
  EXPECT_FALSE(SlidingWindowEstimator::ConfirmsChange(bound, bound2));  // 0.35 >= 0.8 x 0.4
  bound2.mu_lower = 0.3;
  EXPECT_TRUE(SlidingWindowEstimator::ConfirmsChange(bound, bound2));
}

TEST(ChangeDetection, OptionsAreValidated) {
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"change_drift", "-1"}, {"change_threshold", "0"}, {"change_model_error", "-0.1"}, {"change_floor", "0"}}) {
    try {
      (void)CreateEstimator("lm", {{k, v}});
      ADD_FAILURE() << k << "=" << v << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(k), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mubench
