// `brush_lm` (estimators/brush_lm.h): its brush model against the project's
// brush truth (core/brush.h), exact recovery on brush data, agreement with an
// independent minimisation of the same cost (a dense grid and golden-section
// search), only bounds below half the grip on brush and Magic-Formula truth,
// bad samples, options.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/error.h"
#include "core/force_source.h"
#include "datasets/road.h"
#include "datasets/simulator.h"
#include "estimators/brush_lm.h"
#include "estimators/registry.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::BrushSweep;
using testing::SweepSpec;

DugoffWindow WindowOf(const std::vector<TireSample>& samples, std::size_t first = 0, std::size_t count = SIZE_MAX) {
  DugoffWindow w;
  for (std::size_t i = first; i < samples.size() && i - first < count; ++i)
    if (IsUsable(samples[i], 1e-3)) w.Add(samples[i]);
  return w;
}

MuEstimate RunAll(MuEstimator& est, const std::vector<TireSample>& samples) {
  MuEstimate e;
  for (const auto& s : samples) e = est.Update(s);
  return e;
}

TEST(BrushLm, ModelIsTheBrushTruthsLateralForce) {
  // The estimator's model, written from the window's terms, against
  // core/brush.cc's force (one friction coefficient, no load factor), both
  // signs of alpha, through full sliding; and its derivatives against
  // central differences.
  int checked = 0;
  for (double k : {1.0, 0.85})
    for (double mu : {0.05, 0.3, 0.9, 1.4})
      for (double fz : {1500.0, 4000.0, 7000.0})
        for (double alpha = -0.4; alpha <= 0.4; alpha += 0.0123) {
          TireParams p;
          p.cornering_stiffness_n_per_rad = 60000.0;
          p.stiffness_scale = k;
          p.load_sensitivity_p = 0.0;
          const double fy = BrushTire(p).Forces(fz, 0.0, alpha, mu).fy_n;
          const TireSample s{0, fy, fz, alpha, 60000.0};
          if (!IsUsable(s, 1e-3)) continue;
          // The spec's sign convention: positive alpha gives negative Fy.
          if (alpha > 0) {
            ASSERT_LT(fy, 0.0);
          } else {
            ASSERT_GT(fy, 0.0);
          }
          const DugoffTerm t = DugoffWindow::TermOf(s);
          const double y = BrushLmSolver::Model(t, mu, k);
          ASSERT_GT(y, 0.0);
          EXPECT_NEAR(y, t.y, 1e-9 * fz) << "alpha " << alpha << " mu " << mu << " fz " << fz << " k " << k;
          EXPECT_LE(y, mu * fz * (1 + 1e-12));
          const double h = 1e-6;
          const double dmu = (BrushLmSolver::Model(t, mu + h, k) - BrushLmSolver::Model(t, mu - h, k)) / (2 * h);
          const double dk = (BrushLmSolver::Model(t, mu, k + h) - BrushLmSolver::Model(t, mu, k - h)) / (2 * h);
          EXPECT_NEAR(BrushLmSolver::ModelDmu(t, mu, k), dmu, 1e-5 * fz);
          EXPECT_NEAR(BrushLmSolver::ModelDk(t, mu, k), dk, 1e-5 * fz * (1 + std::abs(t.x)));
          ++checked;
        }
  EXPECT_GT(checked, 1000);
}

TEST(BrushLm, RecoversMuExactlyFromBrushDataThatReachesTheLimit) {
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2}) {
    // 0.25 rad: C |tan a| / Fz up to 4.8, full sliding (3 mu) on part of every cycle.
    const auto data = BrushSweep({.mu = mu, .samples = 2000, .alpha_amp_rad = 0.25});
    const WindowFit f = BrushLmSolver(BrushLmOptions{}).Fit(WindowOf(data));
    ASSERT_TRUE(f.ok) << f.message;
    EXPECT_FALSE(f.bound_only) << f.message;
    EXPECT_NEAR(f.mu, mu, 1e-6) << f.message;
    auto est = CreateEstimator("brush_lm");
    const MuEstimate e = RunAll(*est, data);
    ASSERT_EQ(e.status, MuStatus::kConverged) << "mu " << mu;
    EXPECT_NEAR(*e.mu, mu, 1e-6);
    ASSERT_TRUE(e.mu_lower && e.mu_upper);
    EXPECT_LE(*e.mu_lower, mu * (1 + 1e-9));
    EXPECT_GE(*e.mu_upper, mu * (1 - 1e-9));
    ASSERT_TRUE(e.mean_force_error_n);
    EXPECT_LT(*e.mean_force_error_n, 1e-6);  // the brush model's error, not Dugoff's
  }
}

TEST(BrushLm, FitStiffnessRecoversMuAndTheScale) {
  BrushLmOptions o;
  o.fit_stiffness = true;
  for (double mu : {0.2, 0.9})
    for (double k : {0.8, 1.0, 1.2}) {
      const WindowFit f =
          BrushLmSolver(o).Fit(WindowOf(BrushSweep({.mu = mu, .samples = 2000, .alpha_amp_rad = 0.25, .stiffness_scale = k})));
      ASSERT_TRUE(f.ok) << f.message;
      EXPECT_FALSE(f.bound_only) << f.message;
      EXPECT_NEAR(f.mu, mu, 1e-6) << "k " << k;
      EXPECT_NEAR(f.stiffness_scale, k, 1e-6) << "mu " << mu;
    }
  // The stiffness trap (DESIGN.md) on brush data: a tire 10 % softer than
  // nominal seen in its linear range. The mu-only fit explains the soft tire
  // with a low mu; the joint fit finds the scale, and neither claims mu.
  const auto soft = BrushSweep({.mu = 0.9, .samples = 4000, .alpha_amp_rad = testing::LinearAmplitude(0.9), .stiffness_scale = 0.9});
  const WindowFit joint = BrushLmSolver(o).Fit(WindowOf(soft, 0, 2000));
  EXPECT_NEAR(joint.stiffness_scale, 0.9, 1e-3);
  EXPECT_TRUE(joint.bound_only) << joint.message;
  for (const char* fit_stiffness : {"false", "true"}) {
    auto est = CreateEstimator("brush_lm", {{"fit_stiffness", fit_stiffness}});
    for (const auto& s : soft) {
      const MuEstimate e = est->Update(s);
      ASSERT_NE(e.status, MuStatus::kConverged) << "fit_stiffness " << fit_stiffness << ": mu " << e.mu.value_or(-1);
    }
  }
}

// Why the conformance suite's exact checks give brush_lm brush data: on
// Dugoff data (force mu Fz (1 - lambda / 2) past half the grip, reaching
// mu Fz only asymptotically) the brush fit is low by model error.
TEST(BrushLm, OnDugoffDataTheFitIsLowByModelError) {
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2}) {
    const WindowFit f = BrushLmSolver(BrushLmOptions{}).Fit(
        WindowOf(testing::DugoffSweep({.mu = mu, .samples = 2000, .alpha_amp_rad = 0.15})));
    ASSERT_TRUE(f.ok);
    std::cout << fmt::format("[ brush_lm on Dugoff data ] mu {:.2f}: fitted {:.4f} ({:+.1f} %)\n", mu, f.mu, 100 * (f.mu / mu - 1));
    EXPECT_LT(f.mu, mu * (1 - 1e-3));
    EXPECT_GT(f.mu, mu * 0.8);
  }
}

// The cost's minimum found independently: a grid at 1e-3 over [0.01, 2],
// then golden-section search on the grid's best bracket.
double GoldenSectionMinimum(const DugoffWindow& w) {
  double best = 0.01, best_cost = INFINITY;
  for (int i = 0; i <= 1990; ++i) {
    const double mu = 0.01 + 1e-3 * i;
    const double c = BrushLmSolver::Cost(w, mu);
    if (c < best_cost) {
      best_cost = c;
      best = mu;
    }
  }
  double a = std::max(0.01, best - 1e-3), b = std::min(2.0, best + 1e-3);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = BrushLmSolver::Cost(w, x1), f2 = BrushLmSolver::Cost(w, x2);
  while (b - a > 1e-10) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = BrushLmSolver::Cost(w, x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = BrushLmSolver::Cost(w, x2);
    }
  }
  return 0.5 * (a + b);
}

TEST(BrushLm, AgreesWithAGridAndGoldenSectionMinimisation) {
  std::vector<DugoffWindow> windows;
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2})
    for (double noise : {0.0, 40.0, 300.0})
      for (double amp : {0.06, 0.12, 0.25})
        windows.push_back(WindowOf(BrushSweep({.mu = mu, .samples = 2000, .alpha_amp_rad = amp, .fy_noise_n = noise, .seed = 5})));
  // Magic-Formula truth from the simulator (hub forces with sensor noise):
  // the model is wrong there, the minimisation must still agree.
  for (const char* road : {"wet", "snow", "ice"}) {
    SimulationConfig cfg;
    cfg.roads = {ParseRoadState(road, "test")};
    const auto s = TireSamplesFromColumns(Simulate(cfg), "", kFL);
    for (std::size_t start = 0; start + 2000 <= s.size(); start += 2000) windows.push_back(WindowOf(s, start, 2000));
  }
  int agreed = 0, interior = 0;
  double worst = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const DugoffWindow& w = windows[i];
    const WindowFit f = BrushLmSolver(BrushLmOptions{}).Fit(w);
    ASSERT_TRUE(f.ok) << f.message;
    const double ref = GoldenSectionMinimum(w);
    // LM never ends above the reference's cost, and finds the same minimum.
    EXPECT_LE(f.cost, BrushLmSolver::Cost(w, ref) * (1 + 1e-9) + 1e-9) << "window " << i;
    EXPECT_NEAR(f.mu, ref, 1e-4) << "window " << i << ": " << f.message;
    worst = std::max(worst, std::abs(f.mu - ref));
    agreed += std::abs(f.mu - ref) <= 1e-4;
    interior += ref > 0.011 && ref < 1.999;
  }
  std::cout << fmt::format("[ brush_lm vs golden section ] {} windows ({} interior minima), {} within 1e-4, worst {:.2e}\n",
                           windows.size(), interior, agreed, worst);
  EXPECT_GT(interior, 40);
}

TEST(BrushLm, BelowHalfTheGripOnBrushDataOnlyABound) {
  for (double mu : {0.2, 0.6, 0.9, 1.2})
    for (double noise : {0.0, 40.0}) {
      const auto data =
          BrushSweep({.mu = mu, .samples = 6000, .alpha_amp_rad = testing::LinearAmplitude(mu), .fy_noise_n = noise, .seed = 9});
      // The fit itself is close (the data is the model's), but the tire never
      // used half of its grip: the solver says bound_only.
      const WindowFit f = BrushLmSolver(BrushLmOptions{}).Fit(WindowOf(data, 0, 2000));
      ASSERT_TRUE(f.ok);
      EXPECT_TRUE(f.bound_only) << "mu " << mu << " noise " << noise << ": " << f.message;
      auto est = CreateEstimator("brush_lm");
      int bounds = 0;
      for (const auto& s : data) {
        const MuEstimate e = est->Update(s);
        ASSERT_NE(e.status, MuStatus::kConverged) << "mu " << mu << " noise " << noise << ": " << *e.mu;
        if (e.status == MuStatus::kLowerBound && e.fresh) {
          ++bounds;
          ASSERT_TRUE(e.mu_lower);
          EXPECT_LE(*e.mu_lower, mu * (1 + 1e-9));
          EXPECT_GT(*e.mu_lower, 0.2 * mu);  // the bound carries information
        }
      }
      EXPECT_GT(bounds, 0);
    }
}

TEST(BrushLm, BelowHalfTheGripOnMagicFormulaTruthNoConfidentNumber) {
  // The seed's chicane on a dry road, at 60 km/h near half the grip
  // (DESIGN.md) and slower, below it, and a slalom: the Magic Formula bends
  // earlier than the brush tire, so a brush fit explains the bend with a low
  // mu; below half the grip the estimate must not be claimed.
  int fits = 0, converged = 0, low_windows = 0;
  for (const auto& [scenario, speed_kmh] : std::vector<std::pair<std::string, double>>{
           {"chicane", 60.0}, {"chicane", 50.0}, {"chicane", 40.0}, {"slalom", 50.0}}) {
    SimulationConfig cfg;
    cfg.scenario = scenario;
    cfg.scenario_params["speed_kmh"] = speed_kmh;
    cfg.roads = {ParseRoadState("dry", "test")};
    const Dataset ds = Simulate(cfg);
    for (const char* forces : {"true_", ""})
      for (int wheel : {kFL, kRL}) {
        const auto samples = TireSamplesFromColumns(ds, forces, wheel);
        const auto mu = TrueMu(ds, wheel);
        const std::string sw(kWheelNames[wheel]);
        const auto& fx = ds.Get("true_fx_" + sw);
        const auto& fy = ds.Get("true_fy_" + sw);
        const auto& fz = ds.Get("true_fz_" + sw);
        auto est = CreateEstimator("brush_lm", {{"step", "250"}});
        for (std::size_t i = 0; i < samples.size(); ++i) {
          const MuEstimate e = est->Update(samples[i]);
          if (!e.fresh || !e.solved) continue;
          double peak = 0;
          for (std::size_t j = i >= 1999 ? i - 1999 : 0; j <= i; ++j) peak = std::max(peak, std::hypot(fx[j], fy[j]) / (mu[j] * fz[j]));
          ++fits;
          if (e.mu_lower && peak < 0.6) {
            EXPECT_LE(*e.mu_lower, mu[i] * (1 + 1e-9));
          }
          // Between half and 0.6 of the grip a number may be right; it must not be far off.
          if (peak < 0.6 && e.mu) {
            EXPECT_LT(std::abs(*e.mu - mu[i]), 0.15) << scenario << " sample " << i << ", peak " << peak;
          }
          if (peak >= 0.5) continue;
          ++low_windows;
          if (e.status == MuStatus::kConverged) ++converged;
          EXPECT_NE(e.status, MuStatus::kConverged) << scenario << " " << speed_kmh << " km/h " << forces << sw << " sample " << i << ": mu " << *e.mu
                                                    << " true " << mu[i] << ", peak utilisation " << peak;
        }
      }
  }
  std::cout << fmt::format("[ brush_lm MF truth, dry ] {} fits, {} with peak utilisation < 0.5, {} of them converged\n", fits,
                           low_windows, converged);
  EXPECT_GT(low_windows, 20);
}

TEST(BrushLm, SkipsBadSamples) {
  const double nan = std::nan("");
  const std::vector<TireSample> bad = {{0, -500, 4000, 0.0, 60000},  {0, -500, -10, 0.02, 60000}, {0, nan, 4000, 0.02, 60000},
                                       {0, -500, 4000, nan, 60000},  {0, -500, 4000, 0.02, 0.0},  {0, -1e12, 4000, 0.02, 60000},
                                       {0, INFINITY, 4000, 0.02, 60000}};
  // Every 7th sample of an exact brush sweep replaced by a bad one: the fit
  // is as exact as before, and every bad sample is counted.
  auto data = BrushSweep({.mu = 0.6, .samples = 2000, .alpha_amp_rad = 0.25});
  std::size_t replaced = 0, unusable = 0;
  for (const auto& s : data) unusable += !IsUsable(s, 1e-3);  // |alpha| < 1 mrad at the sweep's zero crossings
  for (std::size_t i = 3; i < data.size(); i += 7) {
    const double t = data[i].t_s;
    unusable -= !IsUsable(data[i], 1e-3);
    data[i] = bad[replaced++ % bad.size()];
    data[i].t_s = t;
  }
  auto est = CreateEstimator("brush_lm");
  const MuEstimate e = RunAll(*est, data);
  ASSERT_EQ(e.status, MuStatus::kConverged);
  EXPECT_NEAR(*e.mu, 0.6, 1e-6);
  EXPECT_EQ(e.samples_skipped, replaced + unusable);
  EXPECT_EQ(e.samples_used, data.size() - replaced - unusable);
  EXPECT_GT(replaced, 280u);
  // Only bad samples: never a number, never NaN.
  auto est2 = CreateEstimator("brush_lm");
  for (int rep = 0; rep < 400; ++rep)
    for (const auto& s : bad) {
      const MuEstimate b = est2->Update(s);
      ASSERT_NE(b.status, MuStatus::kConverged);
      ASSERT_FALSE(b.mu);
      if (b.mu_lower) {
        ASSERT_TRUE(std::isfinite(*b.mu_lower));
      }
    }
}

TEST(BrushLm, ChangeTestUsesTheBrushTireAsItsReference) {
  // A long stationary run on one road (brush truth at the limit, with noise):
  // with the Dugoff tire as the change test's reference the brush data would
  // sit off it near the limit; with the fitted brush tire no change is seen.
  const auto data = BrushSweep({.mu = 0.6, .samples = 20000, .alpha_amp_rad = 0.25, .fy_noise_n = 40.0, .seed = 4});
  auto est = CreateEstimator("brush_lm");
  int changes = 0, converged = 0;
  for (const auto& s : data) {
    const MuEstimate e = est->Update(s);
    changes += e.road_change;
    if (e.fresh && e.status == MuStatus::kConverged) {
      ++converged;
      EXPECT_NEAR(*e.mu, 0.6, 0.01);
    }
  }
  EXPECT_EQ(changes, 0);
  EXPECT_GE(converged, 9);
}

TEST(BrushLm, OptionErrors) {
  EXPECT_NO_THROW(CreateEstimator("brush_lm", {{"fit_stiffness", "true"}, {"k_min", "0.7"}, {"min_utilisation", "0.6"}}));
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"min_utilisation", "1.5"}, {"min_utilisation", "-0.1"}, {"max_relative_error", "0"}, {"k_min", "2"},
      {"k_init", "0.2"},          {"max_iterations", "0"},     {"mu_min", "3"},             {"mu_init", "0.001"},
      {"damping_up", "1"},        {"step_tol", "0"},           {"fit_stiffness", "maybe"},  {"window", "0"},
      {"no_such_option", "1"}};
  for (const auto& [key, value] : bad) {
    try {
      CreateEstimator("brush_lm", {{key, value}});
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("brush_lm"), std::string::npos) << e.what();
    }
  }
  const EstimatorInfo* info = FindEstimator("brush_lm");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->kind, "window");
}

}  // namespace
}  // namespace mubench
