// `trail` (estimators/trail.h): its brush force and moment against the
// project's brush truth (core/brush.h, written apart), exact recovery on brush
// data from the moment where the force alone gives a bound, the front-axle
// model from the steering column, honest bounds at low utilisation and on
// straight driving, a road change, bad samples and options.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/magic_formula.h"
#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"
#include "core/rng.h"
#include "estimators/trail.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::BrushSweep;
using testing::SweepSpec;

MuEstimate RunAll(MuEstimator& est, const std::vector<TireSample>& samples) {
  MuEstimate e;
  for (const auto& s : samples) e = est.Update(s);
  return e;
}

TEST(Trail, BrushModelMatchesTheBrushTruth) {
  // core/brush.cc's force and moment (half-length 0.075 sqrt(Fz / 4 kN), so
  // t0 = 0.025 m at 4 kN) against the estimator's closed forms.
  TireParams p;
  p.cornering_stiffness_n_per_rad = testing::kNominalC;
  p.load_sensitivity_p = 0.0;
  const BrushTire tire(p);
  const double tau = p.ContactHalfLength(4000.0) / 3.0;
  for (double mu : {0.1, 0.5, 1.0})
    for (double fz : {2500.0, 4000.0, 6000.0})
      for (double alpha : {0.002, 0.01, 0.03, 0.08, 0.2}) {
        const TireForces f = tire.ForcesMoment(fz, 0.0, alpha, mu);
        double y, m;
        TrailSolver::Brush(fz, testing::kNominalC * std::tan(alpha) / fz, mu, 1.0, tau, &y, &m);
        EXPECT_NEAR(y, -f.fy_n, 1e-9 * fz) << mu << " " << fz << " " << alpha;
        EXPECT_NEAR(m, f.mz_nm, 1e-9 * fz) << mu << " " << fz << " " << alpha;
      }
}

TEST(Trail, RecoversMuFromTheMomentWhereTheForceGivesOnlyABound) {
  // Peak utilisation 0.7: the force is within 10 % of the linear tire's, the
  // trail has fallen to about half.
  for (double mu : {0.2, 0.6, 1.0}) {
    const double amp = std::atan(0.3 * 3.0 * mu * 4000.0 / testing::kNominalC * 0.9);
    TrailEstimator est(TrailOptions{});
    const MuEstimate e = RunAll(est, BrushSweep({.mu = mu, .samples = 3000, .alpha_amp_rad = amp}));
    ASSERT_EQ(e.status, MuStatus::kConverged) << mu;
    EXPECT_NEAR(*e.mu, mu, 2e-3 * mu) << mu;
    EXPECT_LE(*e.mu_lower, mu);
    EXPECT_GE(*e.mu_upper, mu);
    auto lm = CreateEstimator("brush_lm");
    EXPECT_NE(RunAll(*lm, BrushSweep({.mu = mu, .samples = 3000, .alpha_amp_rad = amp})).status, MuStatus::kConverged) << mu;
  }
}

TEST(Trail, NoisyMomentsStillCoverTheTruth) {
  // The hub's noise (50 N, 2 N m): the interval holds the truth.
  for (double mu : {0.3, 0.9}) {
    const double amp = std::atan(0.35 * 3.0 * mu * 4000.0 / testing::kNominalC);
    TrailEstimator est(TrailOptions{});
    const MuEstimate e = RunAll(est, BrushSweep({.mu = mu, .samples = 3000, .alpha_amp_rad = amp, .fy_noise_n = 50.0, .seed = 4}));
    ASSERT_EQ(e.status, MuStatus::kConverged) << mu;
    EXPECT_NEAR(*e.mu, mu, 0.05 * mu) << mu;
    EXPECT_LE(*e.mu_lower, mu);
    EXPECT_GE(*e.mu_upper, mu);
  }
}

TEST(Trail, LowUtilisationAndStraightDrivingGiveOnlyBounds) {
  for (double mu : {0.2, 0.9}) {
    TrailEstimator est(TrailOptions{});
    const auto data = BrushSweep({.mu = mu, .samples = 4000, .alpha_amp_rad = testing::LinearAmplitude(mu) * 0.6, .fy_noise_n = 50.0});
    for (const auto& s : data) {
      const MuEstimate e = est.Update(s);
      ASSERT_NE(e.status, MuStatus::kConverged) << mu;
      if (e.mu_lower) {
        EXPECT_LE(*e.mu_lower, mu);
      }
    }
  }
  // Straight ahead: slip and forces are sensor noise.
  TrailEstimator est(TrailOptions{});
  Rng rng(3);
  for (int i = 0; i < 4000; ++i) {
    TireSample s{i / 426.0, 50.0 * rng.Gaussian(), 4000.0, 0.002 * rng.Gaussian(), testing::kNominalC};
    s.mz_nm = 2.0 * rng.Gaussian();
    ASSERT_NE(est.Update(s).status, MuStatus::kConverged) << i;
  }
}

TEST(Trail, FollowsAStepChangeOfMu) {
  TrailEstimator est(TrailOptions{});
  const double amp = 0.15;
  for (const auto& s : BrushSweep({.mu = 0.9, .samples = 3000, .alpha_amp_rad = amp})) est.Update(s);
  const auto second = BrushSweep({.mu = 0.3, .samples = 3000, .alpha_amp_rad = amp, .t0_s = 3000 / 426.0});
  long settled = -1;
  MuEstimate e;
  for (std::size_t i = 0; i < second.size(); ++i) {
    e = est.Update(second[i]);
    const bool close = e.mu && std::abs(*e.mu - 0.3) < 0.01;
    if (close && settled < 0) settled = static_cast<long>(i);
    if (!close && e.status == MuStatus::kConverged) settled = -1;
  }
  ASSERT_GE(settled, 0);
  EXPECT_LE(settled, 1000);  // a window at most
}

TEST(Trail, FrontAxleModelFromTheSteeringColumn) {
  // The simulator's brush car on a wet chicane: the column torque gives the
  // front axle's moment; the truth forces with it recover mu within 0.1.
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  cfg.tire_model = "brush";
  cfg.roads = {ParseRoadState("wet", "test")};
  const Dataset ds = Simulate(cfg);
  ASSERT_TRUE(ds.Has("steer_torque"));
  const auto samples = TireSamplesFromColumns(ds, "true_", kFL);
  std::size_t with_axle = 0;
  for (const auto& s : samples) with_axle += std::isfinite(s.axle_mz_nm);
  EXPECT_EQ(with_axle, samples.size());
  // The column's moment is the truth's sum of front moments, but for the friction and noise.
  double err = 0, sum = 0;
  const auto& mz_fl = ds.Get("true_mz_fl");
  const auto& mz_fr = ds.Get("true_mz_fr");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    err += std::pow(samples[i].axle_mz_nm - (mz_fl[i] + mz_fr[i]), 2);
    sum += std::pow(mz_fl[i] + mz_fr[i], 2);
  }
  EXPECT_LT(std::sqrt(err / sum), 0.25);  // 0.18 measured: the column friction (6.4 N m at the axle) and the sensor noise
  TrailOptions o;
  o.moment = "steer_torque";
  TrailEstimator est(o);
  int converged = 0, wrong = 0;
  for (const auto& s : samples) {
    const MuEstimate e = est.Update(s);
    if (e.fresh && e.status == MuStatus::kConverged) {
      ++converged;
      wrong += std::abs(*e.mu - 0.6) > 0.1;
    }
  }
  EXPECT_GT(converged, 0);
  EXPECT_EQ(wrong, 0);
}

// Every fresh converged answer of `trail` over the samples: how many, and how
// many whose 90 % interval misses the truth.
struct Answers {
  int converged = 0, missed = 0;
  int bounds = 0;  ///< fresh lower bounds
};
Answers Count(TrailEstimator& est, const std::vector<TireSample>& samples, const std::vector<double>& mu) {
  Answers a;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const MuEstimate e = est.Update(samples[i]);
    a.bounds += e.fresh && e.status == MuStatus::kLowerBound;
    if (!e.fresh || e.status != MuStatus::kConverged) continue;
    ++a.converged;
    a.missed += !(*e.mu_lower <= mu[i] && mu[i] <= *e.mu_upper);
  }
  return a;
}

TEST(Trail, AnotherTiresBendGivesABoundNotAWrongAnswer) {
  // The Magic Formula truth bends its force earlier than the brush at the
  // same utilisation: on the dry chicane (about 45 % of the grip) a brush fit
  // of the forces alone says mu 0.45-0.55 while the joint fit of force and
  // column moment said 0.6-0.9, and it answered 0.68 with a +-0.08 interval.
  // The checks make it a bound, and on neither road (dry, wet) does an
  // interval miss the truth; the windows give bounds instead.
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  cfg.roads = {ParseRoadState("dry", "test"), ParseRoadState("wet", "test")};
  cfg.mode = RoadMode::kConcat;
  const Dataset ds = Simulate(cfg);
  for (const char* moment : {"steer_torque", "tire"}) {
    TrailOptions o;
    o.moment = moment;
    TrailEstimator est(o);
    const Answers a = Count(est, TireSamplesFromColumns(ds, "true_", kFL), TrueMu(ds, kFL));
    EXPECT_EQ(a.missed, 0) << moment << ": " << a.converged << " answers";
    EXPECT_GT(a.bounds, 10) << moment;
    if (std::string(moment) != "steer_torque") continue;
    // Without the two checks the column route answers wrongly on the dry
    // road; either check alone is enough here.
    for (int checks = 0; checks < 3; ++checks) {
      o.channels_agree = checks == 1;
      o.residual_correlation = checks == 2;
      TrailEstimator other(o);
      const Answers b = Count(other, TireSamplesFromColumns(ds, "true_", kFL), TrueMu(ds, kFL));
      if (checks == 0) {
        EXPECT_GT(b.missed, 0);
      } else {
        EXPECT_EQ(b.missed, 0) << checks;
      }
    }
  }
}

TEST(Trail, AnObserversSlipIsABoundNotAWrongAnswer) {
  // The EKF's forces and slip angles on the brush car: both channels rest on
  // the filter's slip, so they agree with each other and miss the truth
  // together (dry read as 0.55-0.7, wet as 0.5). Their residuals follow each
  // other (lag-one autocorrelation 0.997-0.999): the window holds a few
  // independent samples, the standard error says so, and the answer is a bound.
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  cfg.tire_model = "brush";
  cfg.roads = {ParseRoadState("dry", "test"), ParseRoadState("wet", "test")};
  cfg.mode = RoadMode::kConcat;
  const Dataset ds = Simulate(cfg);
  auto obs = CreateObserver("ekf");
  const auto states = RunObserver(*obs, ds);
  const auto samples = TireSamplesFromStates(ds, states, kFL);
  TrailEstimator est(TrailOptions{});
  const Answers a = Count(est, samples, TrueMu(ds, kFL));
  EXPECT_EQ(a.missed, 0) << a.converged << " answers";
  EXPECT_GT(a.bounds, 10);
}

TEST(Trail, ResidualCorrelationTellsNoiseFromAMissedShape) {
  // White force and moment noise about the right model: rho near 0. The same
  // data against a mu 20 % off: the residuals are the curves' difference,
  // smooth along the sweep, rho near 1.
  Rng rng(7);
  std::vector<TrailTerm> terms;
  const double mu = 0.6, tau = 0.025;
  for (int i = 0; i < 1000; ++i) {
    TrailTerm t;
    t.fz = 4000.0;
    t.x = 0.5 * 3.0 * mu * std::abs(std::sin(2.0 * M_PI * i / 400.0)) + 1e-3;
    TrailSolver::Brush(t.fz, t.x, mu, 1.0, tau, &t.y, &t.m);
    t.y += 20.0 * rng.Gaussian();
    t.m += 1.0 * rng.Gaussian();
    terms.push_back(t);
  }
  TrailFit right;
  right.mu = mu;
  right.tau = tau;
  EXPECT_LT(TrailSolver(TrailOptions{}).ResidualCorrelation(terms, right), 0.1);
  TrailFit wrong = right;
  wrong.mu = 0.8 * mu;
  EXPECT_GT(TrailSolver(TrailOptions{}).ResidualCorrelation(terms, wrong), 0.9);
}

TEST(Trail, MagicFormulaShapeMatchesTheMagicFormulaTruth) {
  // core/magic_formula.cc's force and moment (pure lateral slip, constant
  // stiffness) against TrailShape's g and h with the same shape factors:
  // y = mu Fz g(theta), m = 3 t0 mu Fz h(theta) cos(alpha) (the truth's
  // moment has the cos(alpha) of MF's Mz = -t cos(alpha) Fy).
  TireParams p;
  p.cornering_stiffness_n_per_rad = testing::kNominalC;
  p.load_sensitivity_p = 0.0;
  const MagicFormulaTire tire(p);
  TrailOptions o;
  o.shape = "magic_formula";
  const TrailShape shape = TrailShape::Of(o);
  for (double mu : {0.1, 0.5, 1.0})
    for (double fz : {2500.0, 4000.0, 6000.0})
      for (double alpha : {0.002, 0.01, 0.03, 0.08, 0.2}) {
        const TireForces f = tire.ForcesMoment(fz, 0.0, alpha, mu);
        const double th = testing::kNominalC * std::tan(alpha) / (3.0 * mu * fz);
        double g, gp, h, hp;
        shape.At(th, &g, &gp, &h, &hp);
        const double t0 = p.ContactHalfLength(fz) / 3.0;
        EXPECT_NEAR(mu * fz * g, -f.fy_n, 1e-6 * fz) << mu << " " << fz << " " << alpha;
        EXPECT_NEAR(3.0 * t0 * mu * fz * h * std::cos(alpha), f.mz_nm, 1e-6 * fz) << mu << " " << fz << " " << alpha;
      }
  // The normalisation every shape shares, and the derivatives, by central differences.
  for (const TrailShape& sh : {TrailShape{}, shape}) {
    double g, gp, h, hp;
    sh.At(1e-7, &g, &gp, &h, &hp);
    EXPECT_NEAR(g / 1e-7, 3.0, 1e-5);
    EXPECT_NEAR(h / 1e-7, 1.0, 1e-5);
    for (double th : {0.05, 0.2, 0.5, 0.9, 1.5}) {
      double g1, g2, h1, h2, d;
      sh.At(th, &g, &gp, &h, &hp);
      sh.At(th - 1e-6, &g1, &d, &h1, &d);
      sh.At(th + 1e-6, &g2, &d, &h2, &d);
      if (!sh.magic_formula && std::abs(th - 1.0) < 1e-3) continue;
      EXPECT_NEAR(gp, (g2 - g1) / 2e-6, 1e-5) << th;
      EXPECT_NEAR(hp, (h2 - h1) / 2e-6, 1e-5) << th;
    }
  }
}

TEST(Trail, ACalibratedTireIsReadFromHalfItsGrip) {
  // The simulator's Magic Formula car on the chicane: on the dry road (up
  // to about 52 % of the grip) and the wet one, the Magic Formula shape with
  // the tire's load sensitivity (p = 2) reads mu within 0.03; the brush
  // shape, which is not this tire, gives bounds. The calibrated shape on the
  // brush car (not its tire) gives bounds too: no interval misses.
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  cfg.roads = {ParseRoadState("dry", "test"), ParseRoadState("wet", "test")};
  cfg.mode = RoadMode::kConcat;
  TrailOptions mf;
  mf.shape = "magic_formula";
  mf.load_sensitivity_p = 2.0;
  for (const char* family : {"magic_formula", "brush"}) {
    cfg.tire_model = family;
    const Dataset ds = Simulate(cfg);
    const auto samples = TireSamplesFromColumns(ds, "true_", kFL);
    const auto mu = TrueMu(ds, kFL);
    TrailEstimator calibrated(mf);
    int on_dry = 0, on_wet = 0, missed = 0, far = 0, bounds = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const MuEstimate e = calibrated.Update(samples[i]);
      bounds += e.fresh && e.status == MuStatus::kLowerBound;
      if (!e.fresh || e.status != MuStatus::kConverged) continue;
      on_dry += mu[i] == 0.9;
      on_wet += mu[i] == 0.6;
      far += std::abs(*e.mu - mu[i]) > 0.03;
      missed += !(*e.mu_lower <= mu[i] && mu[i] <= *e.mu_upper);
    }
    EXPECT_EQ(missed, 0) << family;
    EXPECT_GT(bounds, 0) << family;
    if (std::string(family) == "magic_formula") {
      EXPECT_GT(on_dry, 0);
      EXPECT_GT(on_wet, 0);
      EXPECT_EQ(far, 0);
      TrailEstimator brush(TrailOptions{});
      EXPECT_EQ(Count(brush, samples, mu).converged, 0);
    }
  }
}

TEST(Trail, WithoutAMomentThereIsNoData) {
  TrailEstimator est(TrailOptions{});
  for (auto s : BrushSweep({.mu = 0.5, .samples = 2000, .alpha_amp_rad = 0.1})) {
    s.mz_nm = NAN;
    const MuEstimate e = est.Update(s);
    ASSERT_EQ(e.status, MuStatus::kNoData);
  }
  EXPECT_EQ(est.Update({}).samples_skipped, 2001u);
}

TEST(Trail, OptionsAreChecked) {
  EXPECT_THROW(CreateEstimator("trail", {{"moment", "wheel"}}), InputError);
  EXPECT_THROW(CreateEstimator("trail", {{"step", "0"}}), InputError);
  EXPECT_THROW(CreateEstimator("trail", {{"mu_init", "5"}}), InputError);
  EXPECT_THROW(CreateEstimator("trail", {{"tau_min", "0"}}), InputError);
  EXPECT_NO_THROW(CreateEstimator("trail", {{"moment", "tire"}, {"fit_stiffness", "false"}}));
  EXPECT_EQ(FindEstimator("trail")->inputs, std::vector<std::string>{"mz|steer_torque"});
}

TEST(Trail, TheInputsFollowTheMomentOption) {
  // A rear tire with a hub moment and no column, a front tire of a source
  // that has only the column: each moment option runs where its moment is.
  const EstimatorInfo& info = *FindEstimator("trail");
  std::vector<TireSample> rear(10), front(10);
  for (auto& s : rear) s.mz_nm = 5.0;
  for (auto& s : front) s.axle_mz_nm = 10.0;
  EXPECT_EQ(MissingInputs(info, rear, false), "");
  EXPECT_EQ(MissingInputs(info, front, false), "");
  EXPECT_EQ(MissingInputs(info, rear, false, {{"moment", "tire"}}), "");
  EXPECT_NE(MissingInputs(info, front, false, {{"moment", "tire"}}).find("aligning moment"), std::string::npos);
  EXPECT_NE(MissingInputs(info, rear, false, {{"moment", "steer_torque"}}).find("steering-column torque"), std::string::npos);
  EXPECT_EQ(MissingInputs(info, front, false, {{"moment", "steer_torque"}}), "");
}

}  // namespace
}  // namespace mubench
