// One conformance suite instantiated for every registered estimator
// (issue: exact recovery, honest bounds, bad input, a step change of mu, and the
// real case of Magic-Formula truth from the simulator).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/filter_mu.h"
#include "estimators/plugin_loader.h"
#include "estimators/registry.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::DugoffSweep;
using testing::SweepSpec;

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  bool online() const { return FindEstimator(GetParam())->kind == "online"; }
  // The exact checks (1, 3, 4) feed noise-free data from the tire model the
  // estimator assumes: a fit can be exact only on its own model. Every
  // estimator assumes Dugoff but brush_lm (the brush tire): on Dugoff data,
  // whose force approaches mu Fz only asymptotically (mu Fz (1 - lambda / 2)),
  // a brush fit is some per cent low, by model error, not by a fault.
  // The bound check (2) runs on Dugoff data for everyone and on its own
  // model's data as well for brush_lm.
  // trail fits the brush tire too, and needs its aligning moment: it runs on
  // brush data only (Dugoff has no moment).
  bool needs_moment() const {
    for (const auto& in : FindEstimator(GetParam())->inputs)
      if (in.find("mz") != std::string::npos) return true;
    return false;
  }
  bool brush() const { return GetParam() == "brush_lm" || needs_moment(); }
  // A longitudinal family (it needs the slip ratio: slip_slope) has its own
  // sweeps (tests/test_slip_slope.cc); the lateral sweeps here say nothing of
  // it, and on the simulator's manoeuvres it must still never be confidently wrong.
  bool longitudinal() const {
    for (const auto& in : FindEstimator(GetParam())->inputs)
      if (in.find("kappa") != std::string::npos) return true;
    return false;
  }
  std::vector<TireSample> Sweep(const SweepSpec& s) const { return brush() ? testing::BrushSweep(s) : DugoffSweep(s); }
  std::unique_ptr<MuEstimator> Make(const OptionMap& o = {}) { return CreateEstimator(GetParam(), o); }
  static void CheckSane(const MuEstimate& e) {
    if (e.mu) {
      ASSERT_TRUE(std::isfinite(*e.mu));
      ASSERT_EQ(e.status, MuStatus::kConverged);
    }
    if (e.mu_lower) {
      ASSERT_TRUE(std::isfinite(*e.mu_lower));
    }
    if (e.mean_force_error_n) {
      ASSERT_TRUE(std::isfinite(*e.mean_force_error_n));
    }
    ASSERT_TRUE(std::isfinite(e.final_cost));
  }
};

// 1. Noise-free truth of the estimator's model (Dugoff for all but brush_lm)
// with enough excitation.
TEST_P(Conformance, RecoversMuFromExcitedDugoffData) {
  if (longitudinal()) GTEST_SKIP() << GetParam() << ": a longitudinal family, tested on its own sweeps (tests/test_slip_slope.cc)";
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2}) {
    auto est = Make();
    const auto data = Sweep({.mu = mu, .samples = online() ? 6000 : 2000, .alpha_amp_rad = 0.15});
    MuEstimate e;
    for (const auto& s : data) {
      e = est->Update(s);
      CheckSane(e);
    }
    if (e.claim_check == ClaimCheck::kTooWide) {
      // An estimator whose own interval is wider than a claim may be (imm's
      // model error on the plateau: 0.22 at mu 0.9, 0.31 at 1.2) reports it
      // as an interval without a point; it must hold the truth.
      ASSERT_EQ(e.status, MuStatus::kLowerBound) << GetParam();
      ASSERT_TRUE(e.mu_lower && e.mu_upper) << GetParam();
      EXPECT_GT(*e.mu_upper - *e.mu_lower, kMaxConvergedWidth) << GetParam();
      EXPECT_LE(*e.mu_lower, mu + 1e-9) << GetParam();
      EXPECT_GE(*e.mu_upper, mu - 1e-9) << GetParam();
      continue;
    }
    ASSERT_EQ(e.status, MuStatus::kConverged) << GetParam() << " mu " << mu << " check " << int(e.claim_check);
    EXPECT_NEAR(*e.mu, mu, online() ? 1e-2 : 1e-3) << GetParam();
    ASSERT_TRUE(e.mu_lower);
    EXPECT_LE(*e.mu_lower, mu * (1 + 1e-9));
  }
}

// 2. Entirely below half the grip: only a bound, and a correct one.
TEST_P(Conformance, BelowHalfTheGripGivesOnlyABound) {
  if (longitudinal()) GTEST_SKIP() << GetParam() << ": a longitudinal family, tested on its own sweeps (tests/test_slip_slope.cc)";
  for (const bool own : {false, true}) {
    if (own && !brush()) continue;  // Dugoff is their own model
    if (!own && needs_moment()) continue;  // Dugoff data has no moment to run on
    for (double mu : {0.2, 0.9}) {
      auto est = Make();
      const SweepSpec spec{.mu = mu, .samples = 4000, .alpha_amp_rad = testing::LinearAmplitude(mu)};
      const auto data = own ? Sweep(spec) : DugoffSweep(spec);
      bool any_bound = false;
      for (const auto& s : data) {
        const MuEstimate e = est->Update(s);
        CheckSane(e);
        ASSERT_NE(e.status, MuStatus::kConverged) << GetParam() << ": a number from data that cannot determine mu";
        if (e.status == MuStatus::kLowerBound) {
          any_bound = true;
          ASSERT_TRUE(e.mu_lower);
          EXPECT_GT(*e.mu_lower, 0.0);
          EXPECT_LE(*e.mu_lower, mu * (1 + 1e-9));
        }
      }
      EXPECT_TRUE(any_bound) << GetParam() << (own ? " (own model)" : "");
    }
  }
}

// 3. Unusable samples are skipped, never fed in, never NaN out.
TEST_P(Conformance, SkipsBadSamples) {
  if (longitudinal()) GTEST_SKIP() << GetParam() << ": a longitudinal family, tested on its own sweeps (tests/test_slip_slope.cc)";
  auto est = Make();
  const double nan = std::nan("");
  const std::vector<TireSample> bad = {
      {0, -500, 4000, 0.0, 60000},       {0, -500, 0.0, 0.02, 60000},    {0, -500, -10, 0.02, 60000},
      {0, nan, 4000, 0.02, 60000},       {0, -500, nan, 0.02, 60000},    {0, -500, 4000, nan, 60000},
      {0, -500, 4000, 0.02, nan},        {0, -1e12, 4000, 0.02, 60000},  {0, -500, 1e12, 0.02, 60000},
      {0, -500, 4000, 0.02, 0.0},        {0, -500, 4000, 1e9, 60000},    {0, -1e300, 1e300, 1e300, 1e300},
      {0, INFINITY, 4000, 0.02, 60000},  {0, -500, 4000, -INFINITY, 60000}};
  std::size_t fed = 0;
  MuEstimate e;
  for (int rep = 0; rep < 300; ++rep)
    for (const auto& s : bad) {
      e = est->Update(s);
      ++fed;
      CheckSane(e);
      ASSERT_NE(e.status, MuStatus::kConverged);
    }
  EXPECT_EQ(e.samples_skipped, fed);
  // Good data afterwards still works.
  const auto data = Sweep({.mu = 0.6, .samples = online() ? 6000 : 2000 + 2000, .alpha_amp_rad = 0.15});
  for (const auto& s : data) {
    e = est->Update(s);
    CheckSane(e);
  }
  ASSERT_EQ(e.status, MuStatus::kConverged) << GetParam();
  EXPECT_NEAR(*e.mu, 0.6, 1e-2);
}

// 4. A step change of mu mid-stream.
TEST_P(Conformance, ReconvergesAfterAStepChange) {
  if (longitudinal()) GTEST_SKIP() << GetParam() << ": a longitudinal family, tested on its own sweeps (tests/test_slip_slope.cc)";
  auto est = Make();
  auto first = Sweep({.mu = 0.9, .samples = 4000, .alpha_amp_rad = 0.15});
  const auto second = Sweep({.mu = 0.2, .samples = 8000, .alpha_amp_rad = 0.15, .t0_s = 4000 / 426.0});
  for (const auto& s : first) est->Update(s);
  long settled = -1;
  MuEstimate e;
  for (std::size_t i = 0; i < second.size(); ++i) {
    e = est->Update(second[i]);
    CheckSane(e);
    const bool close = e.mu && std::abs(*e.mu - 0.2) < 0.01;
    if (close && settled < 0) settled = static_cast<long>(i);
    if (!close && e.status == MuStatus::kConverged) settled = -1;  // must enter and stay
  }
  ASSERT_GE(settled, 0) << GetParam() << " did not re-converge";
  ASSERT_EQ(e.status, MuStatus::kConverged);
  std::cout << fmt::format("[ step 0.9 -> 0.2 ] {}: within 0.01 after {} samples ({:.2f} s at 426 Hz)\n", GetParam(), settled,
                           settled / 426.0);
  ::testing::Test::RecordProperty("reconverge_samples", static_cast<int>(settled));
  // A window solver needs one full window of new data; an online one far less.
  EXPECT_LE(settled, online() ? 3000 : 4000);
}

// 5. The real case: Magic-Formula truth from the simulator, with sensor noise.
struct SimCase {
  std::string scenario, road, forces;
};

const std::vector<std::pair<SimCase, Dataset>>& SimData() {
  static const std::vector<std::pair<SimCase, Dataset>> data = [] {
    std::vector<std::pair<SimCase, Dataset>> out;
    const std::vector<SimCase> cases = {
        {"chicane", "dry", "true_"}, {"chicane", "wet", "true_"}, {"chicane", "snow", "true_"}, {"chicane", "ice", "true_"},
        {"chicane", "dry", ""},      {"slalom", "dry", ""},       {"slalom", "wet", ""},       {"double_lane_change", "dry", ""},
        {"straight", "dry", ""},     {"circle", "dry", "true_"},  {"circle", "snow", ""}};
    for (const auto& c : cases) {
      SimulationConfig cfg;
      cfg.scenario = c.scenario;
      cfg.roads = {ParseRoadState(c.road, "test")};
      if (c.scenario == "circle") cfg.scenario_params["duration_s"] = 30.0;
      out.push_back({c, Simulate(cfg)});
    }
    return out;
  }();
  return data;
}

TEST_P(Conformance, MagicFormulaTruthNoConfidentWrongNumberInTheLinearRange) {
  int near = 0, near_converged = 0, linear = 0, linear_wrong = 0;
  double near_err = 0;
  for (const auto& [c, ds] : SimData()) {
    for (int w : {kFL, kRL}) {
      auto est = Make();
      const auto samples = TireSamplesFromColumns(ds, c.forces, w);
      const auto mu = TrueMu(ds, w);
      const std::string sw(kWheelNames[w]);
      const auto& fx = ds.Get("true_fx_" + sw);
      const auto& fy = ds.Get("true_fy_" + sw);
      const auto& fz = ds.Get("true_fz_" + sw);
      std::vector<double> util(samples.size());
      for (std::size_t i = 0; i < util.size(); ++i) util[i] = std::hypot(fx[i], fy[i]) / (mu[i] * fz[i]);
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const MuEstimate e = est->Update(samples[i]);
        CheckSane(e);
        if (!e.fresh || (online() && i % 100 != 0)) continue;
        // The truth's combined utilisation over the last 2000 samples.
        double peak = 0;
        for (std::size_t j = i >= 1999 ? i - 1999 : 0; j <= i; ++j) peak = std::max(peak, util[j]);
        const double err = e.mu ? std::abs(*e.mu - mu[i]) : 0.0;
        if (peak < 0.6) {
          ++linear;
          if (e.status == MuStatus::kConverged && err > 0.15) ++linear_wrong;
        } else if (peak > 0.9) {
          ++near;
          if (e.status == MuStatus::kConverged) {
            ++near_converged;
            near_err += err;
          }
        }
      }
    }
  }
  std::cout << fmt::format(
      "[ MF truth ] {}: linear range {} estimates, {} confident and wrong (> 0.15); near the limit {} estimates, {} converged, "
      "mean |error| {:.3f}\n",
      GetParam(), linear, linear_wrong, near, near_converged, near_converged ? near_err / near_converged : 0.0);
  ::testing::Test::RecordProperty("near_limit_mean_abs_error", near_converged ? near_err / near_converged : -1.0);
  EXPECT_GT(linear, 0);
  EXPECT_EQ(linear_wrong, 0) << GetParam();
  if (!longitudinal()) {
    EXPECT_GT(near_converged, 0) << GetParam() << ": never estimates, even near the limit";
  }
}

// Plugins named by MUBENCH_PLUGIN_PATH join the suite like built-in
// estimators (tests/plugin_test.sh runs it so on the example plugin).
std::vector<std::string> AllEstimators() {
  try {
    LoadPluginsFromEnvironment();
  } catch (const InputError& e) {
    std::cerr << "mubench conformance: " << e.what() << "\n";
    std::exit(2);
  }
  std::vector<std::string> names;
  for (const auto& e : Estimators())
    if (e.create) names.push_back(e.name);  // vehicle-level ones have their own test
  return names;
}

INSTANTIATE_TEST_SUITE_P(Registered, Conformance, ::testing::ValuesIn(AllEstimators()),
                         [](const auto& info) {
                           std::string name = info.param;  // a test name is [A-Za-z0-9_]
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

TEST(Registry, EveryEstimatorHasOptionsAndRejectsUnknownOnes) {
  for (const auto& e : Estimators()) {
    EXPECT_FALSE(e.options().empty()) << e.name;
    if (e.create)
      EXPECT_THROW(CreateEstimator(e.name, {{"no_such_option", "1"}}), InputError) << e.name;
    else
      EXPECT_THROW(CreateVehicleEstimator(e.name, {{"no_such_option", "1"}}), InputError) << e.name;
  }
  EXPECT_THROW(CreateEstimator("kalman_magic"), InputError);
  EXPECT_THROW(CreateEstimator("lm", {{"window", "0"}}), InputError);
  EXPECT_THROW(CreateEstimator("lm", {{"window", "ten"}}), InputError);
  EXPECT_THROW(CreateEstimator("nlopt", {{"algorithm", "GN_MAGIC"}}), InputError);
}

}  // namespace
}  // namespace mubench
