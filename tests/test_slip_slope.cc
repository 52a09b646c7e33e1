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

MuEstimate RunAll(MuEstimator& est, const std::vector<TireSample>& samples) {
  MuEstimate e;
  for (const auto& s : samples) e = est.Update(s);
  return e;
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
  const BrushTire tire(Params());
  const auto data = Ramp(tire, 0.9, 0.02, 0.0, 0.0, 1, 0.0, 2000);  // up to a third of the grip
  std::vector<SlipSlopeTerm> terms;
  for (const auto& s : data) terms.push_back({s.fx_n / s.fz_n, s.kappa, s.fz_n, std::abs(s.fx_n) / s.fz_n});
  const double k = FitSlipSlope(terms, SlipSlopeOptions{}).slope;
  SlipSlopeOptions o;
  o.slope_map = fmt::format("{}:0.3,{}:0.9", k / 2, k * 2);  // k maps to 0.3 + 0.6 (k - k/2) / (1.5 k) = 0.5
  SlipSlopeEstimator est(o);
  const MuEstimate e = RunAll(est, data);
  ASSERT_EQ(e.status, MuStatus::kConverged);
  EXPECT_NEAR(*e.mu, 0.5, 5e-3);  // the window's slope, not the whole ramp's
  EXPECT_NEAR(*e.mu_upper - *e.mu, o.map_error, 1e-12);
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
