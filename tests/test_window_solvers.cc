// The window solvers against each other and against the exact global minimum:
// lm, ceres_lm, nlopt (gradient-based and derivative-free) and exact agree on
// windows with a unique minimum; on a window where LM from 0.01 stops in a
// local minimum, exact finds the global one.
#include <cmath>

#include <gtest/gtest.h>

#include "core/dugoff.h"
#include "estimators/ceres_lm.h"
#include "estimators/exact.h"
#include "estimators/lm.h"
#include "estimators/nlopt_fit.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

DugoffWindow WindowOf(const std::vector<TireSample>& samples) {
  DugoffWindow w;
  for (const auto& s : samples)
    if (IsUsable(s, 1e-3)) w.Add(s);
  return w;
}

WindowFit FitWith(const std::string& solver, const DugoffWindow& w) {
  if (solver == "lm") return LmSolver(LmOptions{}).Fit(w);
  if (solver == "ceres_lm") return CeresLmSolver(CeresLmOptions{}).Fit(w);
  if (solver == "exact") return ExactSolver(ExactOptions{}).Fit(w);
  NloptOptions o;
  o.algorithm = solver;
  if (solver.rfind("LN_", 0) == 0) o.xtol_rel = 1e-13;
  return NloptSolver(o).Fit(w);
}

TEST(WindowSolvers, AgreeOnWindowsWithAUniqueMinimum) {
  int windows = 0;
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2})
    for (double noise : {0.0, 40.0})
      for (double scale : {0.9, 1.0}) {
        const DugoffWindow w = WindowOf(testing::DugoffSweep(
            {.mu = mu, .samples = 2000, .alpha_amp_rad = 0.15, .stiffness_scale = scale, .fy_noise_n = noise, .seed = 3}));
        const WindowFit exact = FitWith("exact", w);
        // The exact minimum is unique here: the cost rises on both sides.
        ASSERT_LT(exact.cost, w.Cost(exact.mu * 0.99));
        ASSERT_LT(exact.cost, w.Cost(exact.mu * 1.01));
        for (const char* s : {"lm", "ceres_lm", "LD_MMA", "LN_BOBYQA"}) {
          const WindowFit f = FitWith(s, w);
          ASSERT_TRUE(f.ok) << s << ": " << f.message;
          EXPECT_NEAR(f.mu, exact.mu, 1e-6) << s << " mu " << mu << " noise " << noise << " scale " << scale;
        }
        ++windows;
      }
  EXPECT_EQ(windows, 20);
}

TEST(WindowSolvers, ExactMatchesABruteForceGrid) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const DugoffWindow w = WindowOf(
        testing::DugoffSweep({.mu = 0.3 * seed, .samples = 600, .alpha_amp_rad = 0.05 * seed, .fy_noise_n = 200.0, .seed = seed}));
    const WindowFit exact = FitWith("exact", w);
    double best = INFINITY;
    for (double mu = 0.01; mu <= 2.0; mu += 1e-4) best = std::min(best, w.Cost(mu));
    EXPECT_LE(exact.cost, best * (1 + 1e-12)) << "seed " << seed;
  }
}

// Two groups of samples: many at a small slip that imply mu = 0.15 (their
// breakpoint is 0.2) and one at a large slip that implies mu = 0.3. The cost
// has a local minimum near 0.16 and its global minimum at 0.3.
TEST(WindowSolvers, ExactFindsTheGlobalMinimumWhereLmStopsInALocalOne) {
  DugoffWindow w;
  const double a1 = std::atan(0.2 * 4000 / 120000.0), a2 = std::atan(2.0 * 4000 / 120000.0);
  for (int i = 0; i < 200; ++i) w.Add({0, DugoffLateralForce(60000, std::tan(a1), 4000, 0.15), 4000, a1, 60000});
  w.Add({0, DugoffLateralForce(60000, std::tan(a2), 4000, 0.3), 4000, a2, 60000});
  const WindowFit lm = FitWith("lm", w);
  const WindowFit exact = FitWith("exact", w);
  ASSERT_TRUE(lm.ok);
  EXPECT_NEAR(lm.mu, 0.1645, 1e-3);  // the local minimum
  EXPECT_NEAR(exact.mu, 0.3, 1e-9);  // the global one
  EXPECT_LT(exact.cost, 0.6 * lm.cost);
  // It is a true local minimum of the cost, not an early stop.
  EXPECT_LT(lm.cost, w.Cost(lm.mu - 1e-3));
  EXPECT_LT(lm.cost, w.Cost(lm.mu + 1e-3));
}

TEST(WindowSolvers, ZeroJacobianEndsLm) {
  // Linear-range data: at mu0 every sample is already insensitive.
  const DugoffWindow w = WindowOf(testing::DugoffSweep({.mu = 0.9, .samples = 400, .alpha_amp_rad = 0.004, .fy_noise_n = 10}));
  LmOptions o;
  o.bounds.mu_init = 1.5;
  const WindowFit f = LmSolver(o).Fit(w);
  EXPECT_TRUE(f.ok);
  EXPECT_EQ(f.iterations, 1);
  EXPECT_NE(f.message.find("zero Jacobian"), std::string::npos);
}

TEST(WindowSolvers, FailuresAreStatusesNotAborts) {
  const DugoffWindow w = WindowOf(testing::DugoffSweep({.mu = 0.6, .samples = 400}));
  LmOptions lo;
  lo.max_iterations = 1;
  EXPECT_FALSE(LmSolver(lo).Fit(w).ok);  // iteration limit: diverged
  NloptOptions no;
  no.max_evaluations = 2;
  const WindowFit f = NloptSolver(no).Fit(w);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("maxeval"), std::string::npos);
  CeresLmOptions co;
  co.max_iterations = 1;
  co.function_tolerance = co.parameter_tolerance = co.gradient_tolerance = 1e-30;
  EXPECT_FALSE(CeresLmSolver(co).Fit(w).ok);
}

}  // namespace
}  // namespace mubench
