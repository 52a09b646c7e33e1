// The claim guard (estimators/claim_guard.h): the noise quantile against its
// closed form, the model-free bound of a span, and each rule on hand-made
// answers.
#include <cmath>

#include <gtest/gtest.h>

#include "estimators/claim_guard.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

// Phi^-1(0.99^(1/n)) computed elsewhere (Python's statistics.NormalDist).
TEST(ClaimGuard, NoiseMaxQuantileMatchesTheClosedForm) {
  EXPECT_NEAR(NoiseMaxQuantile(1), 2.3263478740, 1e-6);
  EXPECT_NEAR(NoiseMaxQuantile(2), 2.5749, 1e-3);
  EXPECT_NEAR(NoiseMaxQuantile(100), 3.7177605852, 0.01);   // between powers of two: the chord
  EXPECT_NEAR(NoiseMaxQuantile(2048), 4.4210, 1e-3);
  EXPECT_NEAR(NoiseMaxQuantile(16384), 4.8512517104, 1e-6);
  EXPECT_EQ(NoiseMaxQuantile(1u << 20), NoiseMaxQuantile(16384));  // capped with the span
  for (std::size_t n = 1; n < 20000; n += 97) EXPECT_LE(NoiseMaxQuantile(n), NoiseMaxQuantile(n + 97));
}

TireSample At(double t, double fy, double fz = 4000.0, double var_fy = 0.0) {
  TireSample s{t, fy, fz, -0.02, 60000};
  s.var_fy_n2 = var_fy;
  s.var_fz_n2 = 0.0;
  return s;
}

// A constant use without noise: the bound is the use; with the source's
// variance it is lowered by z(n) sigma; a span from a later time sees only
// what came since; a discontinuity forgets.
TEST(ClaimGuard, BoundOfASpan) {
  EvidenceBound b;
  for (int i = 0; i < 50; ++i) b.Take(At(0.01 * i, 2000.0));
  EXPECT_NEAR(b.Since(0.0), 0.5, 1e-12);
  // A step to half the use: the step's second difference counts as noise
  // from then on (a wider allowance), and a span after it sees 0.25 at most.
  for (int i = 50; i < 100; ++i) b.Take(At(0.01 * i, 1000.0));
  EXPECT_LE(b.Since(0.5), 0.25);
  EXPECT_GT(b.Since(0.5), 0.2);
  EXPECT_GT(b.Since(0.2), b.Since(0.5));  // a span that starts earlier again sees the 0.5
  EXPECT_EQ(b.Since(5.0), 0.0);           // no sample in it
  TireSample d = At(1.0, 400.0);
  d.discontinuity = true;
  b.Take(d);
  EXPECT_NEAR(b.Since(0.0), 0.1, 1e-12);  // forgotten: the one sample since
  EvidenceBound noisy;
  for (int i = 0; i < 64; ++i) noisy.Take(At(0.01 * i, 2000.0, 4000.0, 100.0 * 100.0));  // sigma_u = 0.025
  EXPECT_NEAR(noisy.Since(0.0), 0.5 - NoiseMaxQuantile(64) * 0.025, 1e-9);
  // A sample with a broken value is no evidence.
  noisy.Take(At(0.7, NAN));
  TireSample inf = At(0.71, 3900.0, INFINITY);
  noisy.Take(inf);
  EXPECT_NEAR(noisy.Since(0.0), 0.5 - NoiseMaxQuantile(64) * 0.025, 1e-9);
}

MuEstimate Converged(double mu, double lo, double hi, double from) {
  MuEstimate e;
  e.status = MuStatus::kConverged;
  e.mu = mu;
  e.mu_lower = lo;
  e.mu_upper = hi;
  e.evidence_from_s = from;
  e.evidence_to_s = from;
  return e;
}

TEST(ClaimGuard, EachRule) {
  ClaimGuard g;
  for (int i = 0; i < 99; ++i) g.Apply(At(0.01 * i, 2000.0), {});  // use 0.5, no noise
  const TireSample s = At(0.99, 2000.0);
  // Kept: an interval above the bound.
  MuEstimate e = g.Apply(s, Converged(0.6, 0.55, 0.65, 0.0));
  EXPECT_EQ(e.claim_check, ClaimCheck::kKept);
  EXPECT_EQ(e.status, MuStatus::kConverged);
  // Kept: an interval reaching below 0.5 whose point lies above it.
  e = g.Apply(s, Converged(0.52, 0.4, 0.6, 0.0));
  EXPECT_EQ(e.claim_check, ClaimCheck::kKept);
  EXPECT_EQ(e.status, MuStatus::kConverged);
  // Point below: the point under 0.5, the interval above it: the point is
  // raised to the bound, the interval stays the estimator's.
  e = g.Apply(s, Converged(0.45, 0.4, 0.6, 0.0));
  EXPECT_EQ(e.claim_check, ClaimCheck::kPointBelowBound);
  EXPECT_EQ(e.status, MuStatus::kConverged);
  EXPECT_NEAR(*e.mu, 0.5, 1e-12);
  EXPECT_NEAR(*e.mu_lower, 0.4, 1e-12);
  EXPECT_NEAR(*e.mu_upper, 0.6, 1e-12);
  // Below: the whole interval under the bound: a bound at its own lower end.
  e = g.Apply(s, Converged(0.3, 0.25, 0.35, 0.0));
  EXPECT_EQ(e.claim_check, ClaimCheck::kBelowBound);
  EXPECT_EQ(e.status, MuStatus::kLowerBound);
  EXPECT_FALSE(e.mu);
  EXPECT_FALSE(e.mu_upper);
  EXPECT_NEAR(*e.mu_lower, 0.25, 1e-12);
  // Too wide: an interval without a point, its ends kept.
  e = g.Apply(s, Converged(0.8, 0.6, 1.1, 0.0));
  EXPECT_EQ(e.claim_check, ClaimCheck::kTooWide);
  EXPECT_EQ(e.status, MuStatus::kLowerBound);
  EXPECT_FALSE(e.mu);
  EXPECT_NEAR(*e.mu_lower, 0.6, 1e-12);
  EXPECT_NEAR(*e.mu_upper, 1.1, 1e-12);
  // Exactly 0.2 wide is a claim.
  e = g.Apply(s, Converged(0.7, 0.6, 0.8, 0.0));
  EXPECT_EQ(e.status, MuStatus::kConverged);
  // A point without an interval becomes [mu, mu].
  MuEstimate point = Converged(0.7, 0, 0, 0.0);
  point.mu_lower.reset();
  point.mu_upper.reset();
  e = g.Apply(s, point);
  EXPECT_NEAR(*e.mu_lower, 0.7, 1e-12);
  EXPECT_NEAR(*e.mu_upper, 0.7, 1e-12);
  // A bound's upper end below what the data shows is dropped.
  MuEstimate bound;
  bound.status = MuStatus::kLowerBound;
  bound.mu_lower = 0.2;
  bound.mu_upper = 0.4;
  bound.evidence_from_s = 0.0;
  e = g.Apply(s, bound);
  EXPECT_EQ(e.claim_check, ClaimCheck::kUpperDropped);
  EXPECT_FALSE(e.mu_upper);
  // Road-state probabilities follow: no mass on classes the claim excludes.
  MuEstimate p = Converged(0.3, 0.25, 0.35, 0.0);
  p.road_p = std::array<double, kRoadClasses>{0.0, 0.1, 0.8, 0.1};
  e = g.Apply(s, p);
  ASSERT_TRUE(e.road_p);
  EXPECT_EQ((*e.road_p)[3], 0.0);  // ice: below the claim's own lower end 0.25
  EXPECT_NEAR((*e.road_p)[0] + (*e.road_p)[1] + (*e.road_p)[2], 1.0, 1e-12);
}

// Estimators from the registry answer through the guard; a span starting
// after the high-use samples does not see them.
TEST(ClaimGuard, TheSpanDecides) {
  ClaimGuard g;
  for (int i = 0; i < 50; ++i) g.Apply(At(0.01 * i, 3600.0), {});  // use 0.9
  for (int i = 50; i < 100; ++i) g.Apply(At(0.01 * i, 400.0), {});  // use 0.1
  const MuEstimate ice = Converged(0.12, 0.1, 0.15, 0.5);
  EXPECT_EQ(g.Apply(At(1.0, 400.0), ice).claim_check, ClaimCheck::kKept);
  const MuEstimate stale = Converged(0.12, 0.1, 0.15, 0.0);  // the same claim resting on the dry samples too
  EXPECT_EQ(g.Apply(At(1.01, 400.0), stale).claim_check, ClaimCheck::kBelowBound);
}

}  // namespace
}  // namespace mubench
