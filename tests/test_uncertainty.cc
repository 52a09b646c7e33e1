// The force source's uncertainty inside the estimators (docs/estimators.md,
// "The source's uncertainty"): a term's variances against their analytic
// form, the fit weights, the weighted solvers against each other and the
// weighted minimum against the truth, the errors-in-variables option of the
// excitation test, a fit above its own interval claiming no point, and the
// online and imm estimators' use of the variances. With no variances (the
// truth) every weight is 1 and nothing changes.
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "core/dugoff.h"
#include "core/rng.h"
#include "estimators/ceres_lm.h"
#include "estimators/exact.h"
#include "estimators/excitation.h"
#include "estimators/gradient_descent.h"
#include "estimators/imm.h"
#include "estimators/lm.h"
#include "estimators/nlopt_fit.h"
#include "estimators/rls.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::DugoffSweep;
using testing::kNominalC;

TEST(Uncertainty, TermVariancesAreTheirAnalyticForm) {
  TireSample s{0, -2500.0, 4000.0, 0.06, kNominalC};
  s.var_alpha_rad2 = 1e-6;
  s.var_fy_n2 = 400.0;
  s.var_fz_n2 = 0.0;
  const DugoffTerm t = DugoffWindow::TermOf(s);
  // x = C tan(alpha) / Fz: dx/dalpha by central differences.
  const double h = 1e-7;
  const double dx = kNominalC * (std::tan(s.alpha_rad + h) - std::tan(s.alpha_rad - h)) / (2 * h) / s.fz_n;
  EXPECT_NEAR(t.var_x, dx * dx * s.var_alpha_rad2, 1e-9 * t.var_x);
  // var_f = var_fy + (lambda^2 dlin/dalpha)^2 var_alpha, lambda from y / lin = 2 lambda - lambda^2.
  const double r = t.y / t.lin, lambda = 1.0 - std::sqrt(1.0 - r);
  ASSERT_GT(r, 0.0);
  ASSERT_LT(r, 1.0);
  EXPECT_NEAR(2 * lambda - lambda * lambda, r, 1e-12);
  const double slope = lambda * lambda * dx * s.fz_n;
  EXPECT_NEAR(t.var_f, 400.0 + slope * slope * 1e-6, 1e-6 * t.var_f);
  EXPECT_EQ(t.w, 1.0);
  // The truth (variances 0) and a hub's measured forces (NaN): no uncertainty.
  for (double v : {0.0, static_cast<double>(NAN)}) {
    TireSample u = s;
    u.var_alpha_rad2 = u.var_fy_n2 = u.var_fz_n2 = v;
    const DugoffTerm q = DugoffWindow::TermOf(u);
    EXPECT_EQ(q.var_x, 0.0);
    EXPECT_EQ(q.var_f, 0.0);
  }
}

TEST(Uncertainty, WeightsAreInverseVariancesAveragingAboutOne) {
  DugoffWindow w;
  for (int i = 0; i < 10; ++i) {
    DugoffTerm t{};
    t.var_f = i % 2 ? 400.0 : 100.0;
    w.AddTerm(t);
  }
  w.ApplyWeights();
  // Harmonic mean 160: weights 1.6 and 0.4, a mean of exactly 1.
  for (const auto& t : w.terms()) EXPECT_NEAR(t.w, t.var_f == 100.0 ? 1.6 : 0.4, 1e-12);
  // A ratio beyond 10 is clamped.
  DugoffWindow c;
  for (double v : {1.0, 1.0, 1.0, 1e6}) {
    DugoffTerm t{};
    t.var_f = v;
    c.AddTerm(t);
  }
  c.ApplyWeights();
  EXPECT_EQ(c.terms().back().w, 1.0 / DugoffWindow::kMaxWeightRatio);
  // One term without a variance: the window stays unweighted.
  DugoffWindow m = w;
  DugoffTerm t{};
  m.AddTerm(t);
  m.ApplyWeights();
  for (const auto& u : m.terms()) EXPECT_EQ(u.w, 1.0);
}

// A window whose first half is the tire at mu 0.6 with a small variance and
// whose second half is a source error (forces of a 0.35 road) that the source
// says it is unsure of.
DugoffWindow Heteroscedastic() {
  auto good = DugoffSweep({.mu = 0.6, .samples = 1000, .alpha_amp_rad = 0.15, .fy_noise_n = 20, .seed = 4});
  auto bad = DugoffSweep({.mu = 0.35, .samples = 1000, .alpha_amp_rad = 0.15, .fy_noise_n = 20, .seed = 5});
  DugoffWindow w;
  for (auto& s : good) {
    s.var_fy_n2 = 400.0;
    if (IsUsable(s, 1e-3)) w.Add(s);
  }
  for (auto& s : bad) {
    s.var_fy_n2 = 400.0 * 50;
    if (IsUsable(s, 1e-3)) w.Add(s);
  }
  return w;
}

TEST(Uncertainty, WeightedSolversAgreeAndFindTheCertainSamplesMu) {
  DugoffWindow w = Heteroscedastic();
  const double unweighted = ExactSolver(ExactOptions{}).Fit(w).mu;
  w.ApplyWeights();
  const WindowFit exact = ExactSolver(ExactOptions{}).Fit(w);
  ASSERT_TRUE(exact.ok);
  // The weighted cost's global minimum, by a grid (independent of the quartic pieces).
  double best = 0, best_cost = INFINITY;
  for (double mu = 0.2; mu <= 1.0; mu += 1e-4)
    if (w.Cost(mu) < best_cost) best_cost = w.Cost(mu), best = mu;
  EXPECT_NEAR(exact.mu, best, 2e-4);
  for (const WindowFit& f : {LmSolver(LmOptions{}).Fit(w), CeresLmSolver(CeresLmOptions{}).Fit(w), NloptSolver(NloptOptions{}).Fit(w)}) {
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_NEAR(f.mu, exact.mu, 1e-6);
  }
  // Weights 10 to 0.1 after the clamp (50 x the variance): the weighted fit
  // sits near the certain half's 0.6, the unweighted one between the two.
  EXPECT_NEAR(exact.mu, 0.6, 0.03);
  EXPECT_LT(unweighted, exact.mu - 0.05);
}

TEST(Uncertainty, WithoutVariancesWeightsChangeNothing) {
  const auto samples = DugoffSweep({.mu = 0.5, .samples = 2000, .alpha_amp_rad = 0.12, .fy_noise_n = 30});
  DugoffWindow w;
  for (const auto& s : samples)
    if (IsUsable(s, 1e-3)) w.Add(s);
  DugoffWindow weighted = w;
  weighted.ApplyWeights();
  for (double mu : {0.1, 0.5, 0.9}) EXPECT_EQ(weighted.Cost(mu), w.Cost(mu));
  EXPECT_EQ(ExactSolver(ExactOptions{}).Fit(weighted).mu, ExactSolver(ExactOptions{}).Fit(w).mu);
}

TEST(Uncertainty, AFitAboveItsIntervalDisagrees) {
  ExcitationVerdict v;
  v.determined = true;
  v.mu_lower = 0.3;
  v.mu_upper = 0.5;
  EXPECT_FALSE(v.Disagrees(0.4));
  EXPECT_FALSE(v.Disagrees(0.5));
  EXPECT_TRUE(v.Disagrees(0.52));
  EXPECT_FALSE(v.Disagrees(0.2));  // below the bound the point is raised to it (Clamp), the data's side
  v.mu_upper = NAN;
  EXPECT_FALSE(v.Disagrees(0.9));
}

// A tire at half its grip, seen through a slip angle with noise of the size
// of the top samples' own spread: the least-squares slope over the noisy slip
// demand is flattened (regression dilution). With errors_in_variables the
// test finds the spread mostly noise (reliability below the threshold), the
// corrected slope steeper, and no plateau; without variances nothing changes.
TEST(Uncertainty, ErrorsInVariablesSeesNoPlateauWithinTheSlipNoise) {
  const double mu = 0.9, amp = std::atan(0.5 * mu * 4000.0 / kNominalC), sd = 0.6 * amp;
  Rng rng(11);
  DugoffWindow noisy, clean;
  for (int i = 0; i < 2000; ++i) {
    const double a = amp * std::sin(2.0 * M_PI * i / 400.0);
    const double fz = 4000.0;
    TireSample s{i / 426.0, DugoffLateralForce(kNominalC, std::tan(a), fz, mu), fz, a, kNominalC};
    s.var_fy_n2 = s.var_fz_n2 = 0.0;
    s.var_alpha_rad2 = 0.0;
    if (IsUsable(s, 1e-3)) clean.Add(s);
    s.alpha_rad = a + sd * rng.Gaussian();
    s.var_alpha_rad2 = sd * sd;
    if (IsUsable(s, 1e-3)) noisy.Add(s);
  }
  ExcitationOptions off, on;
  on.errors_in_variables = true;
  const ExcitationVerdict v_off = AssessWindow(noisy, 1.0, 0.0, off), v_on = AssessWindow(noisy, 1.0, 0.0, on);
  EXPECT_LT(v_on.slip_reliability, on.min_slip_reliability);
  EXPECT_FALSE(v_on.determined);
  EXPECT_GT(v_on.plateau_slope_upper, v_off.plateau_slope_upper);
  // The noise-free sweep: reliability 1, the same verdict either way.
  const ExcitationVerdict c_off = AssessWindow(clean, 1.0, 0.0, off), c_on = AssessWindow(clean, 1.0, 0.0, on);
  EXPECT_EQ(c_on.slip_reliability, 1.0);
  EXPECT_EQ(c_on.determined, c_off.determined);
  EXPECT_EQ(c_on.plateau_slope_upper, c_off.plateau_slope_upper);
}

// The online estimators weight an update by its variance relative to the
// running mean: a stream whose uncertain half comes from a 0.35 road moves a
// weighted estimator less than an unweighted one.
TEST(Uncertainty, OnlineEstimatorsWeightTheirUpdates) {
  auto good = DugoffSweep({.mu = 0.6, .samples = 4000, .alpha_amp_rad = 0.15, .fy_noise_n = 20, .seed = 6});
  auto bad = DugoffSweep({.mu = 0.35, .samples = 4000, .alpha_amp_rad = 0.15, .fy_noise_n = 20, .seed = 7});
  std::vector<TireSample> stream;
  for (std::size_t i = 0; i < good.size(); ++i) {
    // Interleaved, 1 in 4 uncertain and wrong.
    TireSample s = i % 4 == 3 ? bad[i] : good[i];
    s.t_s = good[i].t_s;
    s.var_fy_n2 = i % 4 == 3 ? 400.0 * 50 : 400.0;
    stream.push_back(s);
  }
  // The update law's own mu (before the excitation test and the claim rules).
  struct Rls : RlsEstimator {
    using RlsEstimator::RlsEstimator;
    using RlsEstimator::mu;
  };
  struct Gd : GradientDescentEstimator {
    using GradientDescentEstimator::GradientDescentEstimator;
    using GradientDescentEstimator::mu;
  };
  auto final_mu = [&](auto&& make, bool weighted) {
    auto est = make(weighted);
    for (const auto& s : stream) est->Update(s);
    return est->mu();
  };
  auto rls = [](bool weighted) {
    RlsOptions o;
    o.online.weighted = weighted;
    return std::make_unique<Rls>(o);
  };
  auto gd = [](bool weighted) {
    GradientDescentOptions o;
    o.online.weighted = weighted;
    return std::make_unique<Gd>(o);
  };
  for (const auto& [name, w, u] : {std::tuple{"rls", final_mu(rls, true), final_mu(rls, false)},
                                   std::tuple{"gradient_descent", final_mu(gd, true), final_mu(gd, false)}}) {
    ASSERT_TRUE(std::isfinite(w) && std::isfinite(u)) << name;
    EXPECT_LT(std::abs(w - 0.6), std::abs(u - 0.6)) << name << ": weighted " << w << ", unweighted " << u;
  }
}

// The online estimators' fit check: where the memory's least-squares fit
// agrees with the test's interval, the answers are the ones without the check
// (where it does not, on a biased drive's ekf forces, the check removes wrong
// claims: tests/evidence/test_biased_claims.cc).
TEST(Uncertainty, OnlineFitCheckChangesNothingWhereTheFitAgrees) {
  const auto samples = DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15, .fy_noise_n = 20, .seed = 8});
  auto run = [&](bool check, double step) {
    GradientDescentOptions o;
    o.online.fit_check = check;
    o.step = step;
    GradientDescentEstimator est(o);
    std::vector<MuEstimate> out;
    for (const auto& s : samples) out.push_back(est.Update(s));
    return out;
  };
  // A well-tuned law: the fit agrees and the check changes nothing.
  const auto on = run(true, 0.05), off = run(false, 0.05);
  int converged = 0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    ASSERT_EQ(on[i].status, off[i].status) << i;
    if (on[i].mu) EXPECT_EQ(*on[i].mu, *off[i].mu) << i;
    converged += on[i].status == MuStatus::kConverged;
  }
  EXPECT_GT(converged, 1000);
}

// imm with source_variance counts the source's variance as noise in its
// likelihoods: forces the source says are uncertain by 3 kN move no mode's
// probability far enough to claim; without the option they are read as sure.
TEST(Uncertainty, ImmCountsTheSourcesVarianceAsNoise) {
  for (double var : {0.0, 9e6}) {
    auto est = CreateImm({{"source_variance", "true"}});
    MuEstimate e;
    for (auto s : DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15})) {
      s.var_fy_n2 = var;
      e = est->Update(s);
    }
    if (var == 0.0)
      EXPECT_EQ(e.status, MuStatus::kConverged);
    else
      EXPECT_NE(e.status, MuStatus::kConverged);
  }
  auto plain = CreateImm({});
  MuEstimate e;
  for (auto s : DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15})) {
    s.var_fy_n2 = 9e6;
    e = plain->Update(s);
  }
  EXPECT_EQ(e.status, MuStatus::kConverged);
}

}  // namespace
}  // namespace mubench
