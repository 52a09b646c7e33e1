// `slip_slope` (estimators/slip_slope.h): the slope of the linear samples,
// the peak rule on brush and Magic-Formula traction curves, honest bounds
// below the peak and when coasting, the slope-to-mu map, a road change in a
// simulated ramp, bad samples and options.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/error.h"
#include "core/force_source.h"
#include "core/magic_formula.h"
#include "core/rng.h"
#include "core/tire_presets.h"
#include "datasets/simulator.h"
#include "estimators/registry.h"
#include "estimators/slip_slope.h"

namespace mubench {
namespace {

// A traction ramp on one tire: the slip rises from 0 to kappa_max and holds,
// Fx from `tire`, with noise on Fx (N) and kappa.
std::vector<TireSample> Ramp(const TireModel& tire, double mu, double kappa_max, double fx_noise, double kappa_noise, unsigned seed = 1,
                             double offset = 0.0, int rise = 1200) {
  Rng rng(seed);
  std::vector<TireSample> out;
  for (int i = 0; i < 2000; ++i) {
    const double kappa = kappa_max * std::min(1.0, i / static_cast<double>(rise));
    const double fz = 4000.0;
    TireSample s{i / 426.0, 0.0, fz, 0.0, 60000.0};
    s.fx_n = tire.Forces(fz, kappa, 0.0, mu).fx_n + fx_noise * rng.Gaussian();
    s.fy_n = fx_noise * rng.Gaussian();
    s.kappa = kappa + offset + kappa_noise * rng.Gaussian();
    out.push_back(s);
  }
  return out;
}

TireParams Params() {
  TireParams p;
  p.cornering_stiffness_n_per_rad = 60000.0;
  p.load_sensitivity_p = 0.0;
  return p;
}

TEST(SlipSlope, TheLinearSlopeAndOffsetAreTheCurvesOwn) {
  const BrushTire tire(Params());
  const auto data = Ramp(tire, 0.9, 0.008, 0.0, 0.0, 1, 0.003, 2000);  // below a sixth of the grip, a radius error of 0.003
  std::vector<SlipSlopeTerm> terms;
  for (const auto& s : data) terms.push_back({s.fx_n / s.fz_n, s.kappa, s.fz_n, std::abs(s.fx_n) / s.fz_n});
  const SlipSlopeFit f = FitSlipSlope(terms, SlipSlopeOptions{});
  ASSERT_TRUE(f.slope_ok);
  // The brush's initial slope: K_x / Fz (longitudinal stiffness per newton).
  const double k0 = tire.Forces(4000.0, 1e-6, 0.0, 0.9).fx_n / 4000.0 / 1e-6;
  EXPECT_NEAR(f.slope, k0, 0.03 * k0);  // the brush bends by about 3 % at a sixth of its grip
  EXPECT_NEAR(f.offset, 0.003, 2e-4);
}

TEST(SlipSlope, APeakSeenGivesMuOnBrushAndMagicFormulaTires) {
  const BrushTire brush(Params());
  const MagicFormulaTire mf(Params());
  for (const TireModel* tire : {static_cast<const TireModel*>(&brush), static_cast<const TireModel*>(&mf)})
    for (double mu : {0.05, 0.2, 0.6}) {
      // The slip rises through the peak within the window's length: the
      // windows that hold the rise, the peak and the slide answer.
      SlipSlopeEstimator est(SlipSlopeOptions{});
      const double peak = tire->PeakFriction(4000.0, mu);
      int converged = 0;
      for (const auto& s : Ramp(*tire, mu, std::max(0.05, 0.5 * mu), 50.0, 0.002, 2, 0.0, 600)) {  // the peak slip grows with mu
        const MuEstimate e = est.Update(s);
        if (!e.fresh || e.status != MuStatus::kConverged) continue;
        ++converged;
        EXPECT_NEAR(*e.mu, peak, 0.03) << mu;
        EXPECT_LE(*e.mu_lower, peak);
        EXPECT_GE(*e.mu_upper, peak);
      }
      EXPECT_GT(converged, 0) << mu << (tire == &brush ? " brush" : " magic formula");
    }
}

TEST(SlipSlope, BelowThePeakOrCoastingOnlyBounds) {
  const MagicFormulaTire mf(Params());
  for (double mu : {0.3, 0.9}) {
    SlipSlopeEstimator est(SlipSlopeOptions{});
    // Up to about 0.4 of the grip: the curve has not bent enough to show mu.
    for (const auto& s : Ramp(mf, mu, 0.02 * mu, 50.0, 0.002, 3)) {
      const MuEstimate e = est.Update(s);
      ASSERT_NE(e.status, MuStatus::kConverged) << mu;
      if (e.mu_lower) {
        EXPECT_LE(*e.mu_lower, mu);
      }
    }
  }
  SlipSlopeEstimator est(SlipSlopeOptions{});
  for (const auto& s : Ramp(mf, 0.9, 0.0, 50.0, 0.002, 4)) ASSERT_NE(est.Update(s).status, MuStatus::kConverged);
}

TEST(SlipSlope, ASlopeMapAnswersBelowThePeak) {
  // A slow ramp up to a tenth of the grip, with light noise (10 N, slip
  // 0.0005): the map reads the linear range's slope as 0.3 + 0.6 (k - 8) / 24,
  // 0.5 at k = 16. The brush's own bend lowers the local slope by (1 - theta)^2,
  // 7 % at the top of the ramp (theta = 16 x 0.006 / 2.7): 15.0-15.4 seen.
  const BrushTire tire(Params());
  SlipSlopeOptions o;
  o.slope_map = "8:0.3,32:0.9";
  SlipSlopeEstimator est(o);
  int converged = 0;
  for (const auto& s : Ramp(tire, 0.9, 0.006, 10.0, 0.0005, 5, 0.0, 2000)) {
    const MuEstimate e = est.Update(s);
    if (!e.fresh || e.status != MuStatus::kConverged) continue;
    ++converged;
    const LinearSlope& ls = est.last_fit().linear_slope;
    ASSERT_TRUE(ls.ok);
    EXPECT_GT(ls.slope, 16.0 * 0.93 * 0.99);
    EXPECT_LT(ls.slope, 16.0 * 1.01);
    EXPECT_NEAR(*e.mu, 0.3 + 0.6 * (ls.slope - 8.0) / 24.0, 1e-9);
    // The interval: the map at the slope's 90 % interval, widened by map_error.
    EXPECT_NEAR(*e.mu_upper, 0.3 + 0.6 * (ls.slope + kZ90 * ls.sigma - 8.0) / 24.0 + o.map_error, 1e-9);
    EXPECT_NEAR(*e.mu_lower, 0.3 + 0.6 * (ls.slope - kZ90 * ls.sigma - 8.0) / 24.0 - o.map_error, 1e-9);
  }
  EXPECT_GE(converged, 2);
  // A ramp that does not move the slip beyond its noise gives no slope and no mapped answer.
  SlipSlopeEstimator flat(o);
  for (const auto& s : Ramp(tire, 0.9, 0.0005, 50.0, 0.002, 6, 0.0, 2000)) ASSERT_NE(flat.Update(s).status, MuStatus::kConverged);
}

TEST(SlipSlope, TheSlipsNoiseDoesNotFlattenTheSlope) {
  // rho = 12 (kappa - 0.001) with white noise 0.004 on the slip against a
  // ramp's spread of 0.003: least squares on the raw samples would find
  // 12 x 9 / (9 + 16) = 4.3, on 21-sample averages 12 x 0.92 = 11.1; the
  // correction for the averages' remaining noise gives 12.
  Rng rng(11);
  std::vector<SlipSlopeTerm> terms;
  for (int i = 0; i < 2000; ++i) {
    const double kappa = 0.0105 * i / 2000.0;
    const double rho = 12.0 * (kappa - 0.001) + 0.01 * rng.Gaussian();
    terms.push_back({rho, kappa + 0.004 * rng.Gaussian(), 4000.0, std::abs(rho)});
  }
  SlipSlopeOptions o;
  o.kappa_linear = 0.02;
  o.rho_linear = 0.2;
  const LinearSlope ls = FitLinearSlope(terms, o);
  ASSERT_TRUE(ls.ok);
  EXPECT_NEAR(ls.slope, 12.0, 0.25);
  EXPECT_NEAR(ls.offset, 0.001, 3e-4);
  // Its standard error: about 0.08 for white residuals, times the AR(1)
  // factor of averaged neighbours (about 6): 0.54 seen.
  EXPECT_LT(ls.sigma, 1.0);
  EXPECT_GT(ls.sigma, 0.2);
}

TEST(SlipSlope, ASlopeMapSeparatesRoadsWhereTheStiffnessDependsOnThem) {
  // mf_slip_slope: the default Magic Formula whose slip stiffness is 16 mu^0.5
  // per unit slip. Its map (the same law at seven friction levels) on the
  // truth of 0.2 g traction ramps: every window's answer in the road's class
  // (dry >= 0.75 > wet >= 0.4 > snow >= 0.12 > ice), but for the one that
  // still holds the road before (the window answers for its own samples).
  // On mf_default (16 on every road) the same map reads the wet road as
  // dry: the map is the tire's.
  const std::string map = "3.58:0.05,5.06:0.1,7.16:0.2,10.12:0.4,12.39:0.6,15.18:0.9,17.53:1.2";
  auto cls = [](double mu) { return mu >= 0.75 ? 0 : mu >= 0.4 ? 1 : mu >= 0.12 ? 2 : 3; };
  for (const char* tire : {"mf_slip_slope", "mf_default"}) {
    SimulationConfig cfg;
    cfg.scenario = "traction_ramp";
    cfg.scenario_params["level_g"] = 0.2;
    cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("wet", "t"), ParseRoadState("snow", "t"), ParseRoadState("ice", "t")};
    cfg.mode = RoadMode::kConcat;
    (void)ApplyTireChoice(tire, &cfg.tire_model, &cfg.tire, "test");
    const Dataset ds = Simulate(cfg);
    const auto samples = TireSamplesFromColumns(ds, "true_", kFL);
    const auto mu = TrueMu(ds, kFL);
    SlipSlopeOptions o;
    o.slope_map = map;
    SlipSlopeEstimator est(o);
    int right[4] = {0, 0, 0, 0}, wrong[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const MuEstimate e = est.Update(samples[i]);
      if (!e.fresh || e.status != MuStatus::kConverged) continue;
      // A window that began on the road before is not this road's.
      const std::size_t first = i >= 999 ? i - 999 : 0;
      if (mu[first] != mu[i]) continue;
      (cls(*e.mu) == cls(mu[i]) ? right : wrong)[cls(mu[i])]++;
    }
    for (int c = 0; c < 4; ++c) {
      if (std::string(tire) == "mf_slip_slope") {
        EXPECT_GT(right[c], 0) << tire << " class " << c;
        EXPECT_EQ(wrong[c], 0) << tire << " class " << c;
      } else if (c == 1) {
        EXPECT_GT(wrong[c], 0) << tire << " class " << c;  // wet read as dry
      }
    }
  }
}

TEST(SlipSlope, SimulatedRampsOnEveryRoadNeverAConfidentWrongNumber) {
  SimulationConfig cfg;
  cfg.scenario = "traction_ramp";
  cfg.scenario_params["level_g"] = 0.2;
  cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("wet", "t"), ParseRoadState("snow", "t"), ParseRoadState("ice", "t")};
  cfg.mode = RoadMode::kConcat;
  const Dataset ds = Simulate(cfg);
  for (const char* prefix : {"true_", ""}) {
    const auto samples = TireSamplesFromColumns(ds, prefix, kFL);
    const auto mu = TrueMu(ds, kFL);
    SlipSlopeEstimator est(SlipSlopeOptions{});
    int converged = 0, wrong = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const MuEstimate e = est.Update(samples[i]);
      if (!e.fresh || e.status != MuStatus::kConverged) continue;
      ++converged;
      wrong += std::abs(*e.mu - mu[i]) > 0.1;
    }
    EXPECT_GT(converged, 0) << prefix;  // snow and ice: the driven wheel spins
    EXPECT_EQ(wrong, 0) << prefix;
  }
}

TEST(SlipSlope, BadSamplesAreSkippedAndOptionsChecked) {
  SlipSlopeEstimator est(SlipSlopeOptions{});
  TireSample s{0, 0, 4000, 0, 60000};
  s.kappa = NAN;
  s.fx_n = 100;
  EXPECT_EQ(est.Update(s).samples_skipped, 1u);
  s.kappa = 0.01;
  s.fz_n = -1;
  EXPECT_EQ(est.Update(s).samples_skipped, 2u);
  EXPECT_THROW(CreateEstimator("slip_slope", {{"slope_map", "10:0.2"}}), InputError);
  EXPECT_THROW(CreateEstimator("slip_slope", {{"slope_map", "20:0.2,10:0.9"}}), InputError);
  EXPECT_THROW(CreateEstimator("slip_slope", {{"slope_map", "a:b,c:d"}}), InputError);
  EXPECT_THROW(CreateEstimator("slip_slope", {{"flat_share", "2"}}), InputError);
  EXPECT_NO_THROW(CreateEstimator("slip_slope", {{"slope_map", "10:0.2,30:0.9"}}));
  EXPECT_EQ(FindEstimator("slip_slope")->inputs, (std::vector<std::string>{"kappa", "fx"}));
}

}  // namespace
}  // namespace mubench
