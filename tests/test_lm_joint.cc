// The stiffness trap (DESIGN.md): a tire 10 % softer than nominal, seen only in
// its linear range, makes a mu-only fit report a tiny mu (a false ice alarm);
// lm_joint attributes it to the stiffness and reports only a bound.
#include <gtest/gtest.h>

#include "estimators/lm.h"
#include "estimators/lm_joint.h"
#include "estimators/registry.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

MuEstimate Last(MuEstimator& e, const std::vector<TireSample>& data) {
  MuEstimate last;
  for (const auto& s : data) last = e.Update(s);
  return last;
}

TEST(LmJoint, AvoidsTheStiffnessTrap) {
  const auto soft_linear = testing::DugoffSweep(
      {.mu = 0.9, .samples = 2000, .alpha_amp_rad = testing::LinearAmplitude(0.9), .stiffness_scale = 0.9});
  // The seed's LM, run as the paper ran it (its own answer, before the claim
  // guard): a confident, wrong, low number.
  auto seed_lm = FindEstimator("lm")->create({{"excitation", "false"}});
  const MuEstimate trapped = Last(*seed_lm, soft_linear);
  ASSERT_EQ(trapped.status, MuStatus::kConverged);
  EXPECT_LT(*trapped.mu, 0.5);
  // Through the registry the claim guard withdraws the point: it lies below
  // the window's own bound (0.355; estimators/claim_guard.h), so the interval
  // (0.31-0.71) is reported without it.
  auto guarded = CreateEstimator("lm", {{"excitation", "false"}});
  const MuEstimate withdrawn = Last(*guarded, soft_linear);
  EXPECT_EQ(withdrawn.status, MuStatus::kLowerBound);
  EXPECT_NE(withdrawn.claim_check, ClaimCheck::kKept);
  ASSERT_TRUE(withdrawn.mu_lower && trapped.mu_lower && withdrawn.mu_upper);
  EXPECT_EQ(*withdrawn.mu_lower, *trapped.mu_lower);
  EXPECT_LE(*withdrawn.mu_lower, 0.9);
  // lm_joint, even without the excitation test: the stiffness explains the data.
  auto joint = CreateEstimator("lm_joint", {{"excitation", "false"}});
  const MuEstimate j = Last(*joint, soft_linear);
  EXPECT_EQ(j.status, MuStatus::kLowerBound);
  ASSERT_TRUE(j.mu_lower);
  EXPECT_LE(*j.mu_lower, 0.9);
  // The excitation test alone also refuses the seed's LM a number here.
  auto honest_lm = CreateEstimator("lm");
  EXPECT_EQ(Last(*honest_lm, soft_linear).status, MuStatus::kLowerBound);
}

TEST(LmJoint, RecoversMuAndStiffnessNearTheLimit) {
  for (double scale : {0.85, 1.0, 1.15}) {
    DugoffWindow w;
    for (const auto& s : testing::DugoffSweep({.mu = 0.6, .samples = 2000, .alpha_amp_rad = 0.15, .stiffness_scale = scale}))
      if (IsUsable(s, 1e-3)) w.Add(s);
    const WindowFit f = LmJointSolver(LmJointOptions{}).Fit(w);
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_NEAR(f.mu, 0.6, 1e-6) << scale;
    EXPECT_NEAR(f.stiffness_scale, scale, 1e-6);
    // The mu-only LM is biased by the wrong stiffness.
    const WindowFit only = LmSolver(LmOptions{}).Fit(w);
    if (scale != 1.0) {
      EXPECT_GT(std::abs(only.mu - 0.6), 1e-3);
    }
  }
}

}  // namespace
}  // namespace mubench
