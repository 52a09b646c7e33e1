// `lm` (estimators/lm.h): the one-pass iteration is the seed's LM as first
// written (to the last bit: its stopping rule acts at the level of rounding); the opt-in warm start against the global minimum (`exact`) over
// the windows of simulated runs (window 2000, step 50).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/force_source.h"
#include "datasets/road.h"
#include "datasets/simulator.h"
#include "estimators/exact.h"
#include "estimators/lm.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

// The seed's LM as first written: one sequential pass per trial.
double ReferenceCostGradientCurvature(const DugoffWindow& w, double mu, double* gradient, double* curvature) {
  double cost = 0.0, g = 0.0, c = 0.0;
  for (const auto& t : w.terms()) {
    if (mu >= t.breakpoint) {
      const double r = t.lin - t.y;
      cost += r * r;
      continue;
    }
    const double j = t.a - 2.0 * t.b * mu;
    const double r = mu * (t.a - t.b * mu) - t.y;
    cost += r * r;
    g += r * j;
    c += j * j;
  }
  *gradient = g;
  *curvature = c;
  return 0.5 * cost;
}

WindowFit ReferenceLm(const LmOptions& o, const DugoffWindow& w) {
  WindowFit fit;
  double mu = o.bounds.mu_init;
  double lambda = o.initial_damping;
  double g = 0, h = 0;
  double cost = ReferenceCostGradientCurvature(w, mu, &g, &h);
  const double n = static_cast<double>(w.size());
  for (int it = 1; it <= o.max_iterations; ++it) {
    fit.iterations = it;
    if (std::sqrt(2.0 * cost / n) < o.residual_tol_n) {
      fit.message = "residual below tolerance";
      fit.ok = true;
      break;
    }
    if (h == 0.0) {
      fit.message = "zero Jacobian: no sample depends on mu";
      fit.ok = true;
      break;
    }
    bool accepted = false;
    double step = 0;
    const double cost_before = cost;
    while (lambda < 1e16) {
      step = -g / (h * (1.0 + lambda));
      const double mu_new = std::clamp(mu + step, o.bounds.mu_min, o.bounds.mu_max);
      step = mu_new - mu;
      double g_new = 0, h_new = 0;
      const double cost_new = ReferenceCostGradientCurvature(w, mu_new, &g_new, &h_new);
      if (cost_new <= cost) {
        mu = mu_new;
        cost = cost_new;
        g = g_new;
        h = h_new;
        lambda = std::max(lambda / o.damping_down, 1e-12);
        accepted = true;
        break;
      }
      lambda *= o.damping_up;
    }
    const bool stalled = accepted && cost_before - cost <= 1e-15 * cost_before;
    if (!accepted || stalled || std::abs(step) <= o.step_tol * (1.0 + std::abs(mu))) {
      fit.message = !accepted ? "no step lowers the cost" : stalled ? "cost no longer decreases" : "step below tolerance";
      fit.ok = true;
      break;
    }
    if (it == o.max_iterations) fit.message = "iteration limit reached";
  }
  fit.mu = mu;
  fit.cost = cost;
  return fit;
}

// The windows (2000 samples, every `step`) of simulated runs, both wheels of
// the left side, hub forces with sensor noise and the truth.
std::vector<std::vector<DugoffWindow>> SimulatedRuns(int step) {
  std::vector<std::vector<DugoffWindow>> runs;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"chicane", "wet"}, {"chicane", "snow"}, {"chicane", "ice"}, {"chicane", "dry"}, {"slalom", "wet"}};
  for (const auto& [scenario, road] : cases) {
    SimulationConfig cfg;
    cfg.scenario = scenario;
    cfg.roads = {ParseRoadState(road, "test")};
    const Dataset ds = Simulate(cfg);
    for (const char* forces : {"", "true_"})
      for (int wheel : {kFL, kRL}) {
        const auto s = TireSamplesFromColumns(ds, forces, wheel);
        std::vector<DugoffWindow> run;
        for (std::size_t start = 0; start + 2000 <= s.size(); start += static_cast<std::size_t>(step)) {
          DugoffWindow w;
          for (std::size_t i = start; i < start + 2000; ++i)
            if (IsUsable(s[i], 1e-3)) w.Add(s[i]);
          if (w.size() >= 20) run.push_back(std::move(w));
        }
        runs.push_back(std::move(run));
      }
  }
  return runs;
}

const std::vector<std::vector<DugoffWindow>>& Runs50() {
  static const auto runs = SimulatedRuns(50);
  return runs;
}

TEST(Lm, OnePassIterationIsTheSeedsLmToRounding) {
  const LmOptions o;
  LmSolver lm(o);
  int windows = 0, identical = 0;
  auto check = [&](const DugoffWindow& w) {
    const WindowFit ref = ReferenceLm(o, w);
    const WindowFit f = lm.Fit(w);
    ASSERT_EQ(f.ok, ref.ok);
    EXPECT_EQ(f.message, ref.message);
    EXPECT_NEAR(f.mu, ref.mu, 1e-12 * std::abs(ref.mu)) << "window " << windows;
    EXPECT_EQ(f.iterations, ref.iterations);
    EXPECT_NEAR(f.cost, ref.cost, 1e-12 * ref.cost + 1e-9);
    identical += f.mu == ref.mu;
    ++windows;
  };
  for (const auto& run : Runs50())
    for (std::size_t k = 0; k < run.size(); k += 2) check(run[k]);
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2})
    for (double noise : {0.0, 40.0, 300.0})
      for (double amp : {0.03, 0.15}) {
        DugoffWindow w;
        for (const auto& s : testing::DugoffSweep({.mu = mu, .samples = 2001, .alpha_amp_rad = amp, .fy_noise_n = noise, .seed = 7}))
          if (IsUsable(s, 1e-3)) w.Add(s);
        check(w);
      }
  std::cout << fmt::format("[ lm ] {} windows, mu bit-identical on {}\n", windows, identical);
  EXPECT_GT(windows, 400);
}

TEST(Lm, WarmStartAgainstTheGlobalMinimum) {
  LmOptions warm_options;
  warm_options.warm_start = true;
  ExactSolver exact{ExactOptions{}};
  LmSolver cold{LmOptions{}};
  int windows = 0, warm_differs = 0, cold_differs = 0, warm_worse = 0;
  double warm_max = 0, cold_max = 0;
  long long warm_iterations = 0, cold_iterations = 0;
  std::vector<int> histogram(12, 0);
  for (const auto& run : Runs50()) {
    LmSolver warm(warm_options);
    for (std::size_t k = 0; k < run.size(); ++k) {
      const DugoffWindow& w = run[k];
      const WindowFit e = exact.Fit(w), fw = warm.Fit(w), fc = cold.Fit(w);
      ASSERT_TRUE(fw.ok) << fw.message;
      const double dw = std::abs(fw.mu - e.mu), dc = std::abs(fc.mu - e.mu);
      warm_differs += dw > 1e-6;
      cold_differs += dc > 1e-6;
      warm_worse += fw.cost > fc.cost * (1 + 1e-9) + 1e-9;
      warm_max = std::max(warm_max, dw);
      cold_max = std::max(cold_max, dc);
      if (k > 0) {
        warm_iterations += fw.iterations;
        cold_iterations += fc.iterations;
        ++histogram[static_cast<std::size_t>(std::min(fw.iterations, 11))];
        ++windows;
      }
    }
  }
  std::string hist;
  for (std::size_t i = 0; i < histogram.size(); ++i)
    if (histogram[i]) hist += fmt::format(" {}:{}", i, histogram[i]);
  std::cout << fmt::format(
      "[ lm warm start ] {} warm windows (step 50): mean iterations {:.2f} warm, {:.2f} cold; iterations:count{}\n"
      "[ lm warm start ] mu differs from exact (> 1e-6) on {} windows warm (max {:.4f}), {} cold (max {:.4f}); "
      "warm cost above cold on {}\n",
      windows, static_cast<double>(warm_iterations) / windows, static_cast<double>(cold_iterations) / windows, hist,
      warm_differs, warm_max, cold_differs, cold_max, warm_worse);
  ::testing::Test::RecordProperty("warm_mean_iterations", static_cast<double>(warm_iterations) / windows);
  EXPECT_GT(windows, 800);
  // Overlapping windows: the warm start agrees with the global minimum where
  // the cold one does, in about half the iterations.
  EXPECT_LE(warm_differs, cold_differs + windows / 100);
  EXPECT_LT(static_cast<double>(warm_iterations) / windows, 0.6 * static_cast<double>(cold_iterations) / windows);
}

TEST(Lm, ResetForgetsTheWarmStart) {
  LmOptions o;
  o.warm_start = true;
  const auto& run = Runs50()[0];
  LmSolver warm(o), cold{LmOptions{}};
  warm.Fit(run[0]);
  warm.Reset();
  const WindowFit a = warm.Fit(run[10]), b = cold.Fit(run[10]);
  EXPECT_EQ(a.mu, b.mu);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Lm, DiscontinuityRestartsTheWarmStart) {
  // Through the estimator: a `discontinuity` sample must give the solver a
  // cold start, so the first window after it is the cold estimator's.
  auto samples = testing::DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15, .fy_noise_n = 40});
  const auto tail = testing::DugoffSweep({.mu = 0.3, .samples = 2000, .alpha_amp_rad = 0.15, .fy_noise_n = 40, .seed = 5});
  samples.insert(samples.end(), tail.begin(), tail.end());
  samples[6000].discontinuity = true;
  auto warm = CreateLm({{"warm_start", "true"}, {"step", "50"}});
  auto cold = CreateLm({{"step", "50"}});
  MuEstimate ew, ec;
  for (const auto& s : samples) {
    ew = warm->Update(s);
    ec = cold->Update(s);
  }
  ASSERT_TRUE(ew.fresh && ec.fresh);
  EXPECT_NEAR(*ew.mu_lower, *ec.mu_lower, 1e-12);
  ASSERT_EQ(ew.status, ec.status);
  if (ew.mu) {
    EXPECT_NEAR(*ew.mu, *ec.mu, 1e-9);
  }
}

}  // namespace
}  // namespace mubench
