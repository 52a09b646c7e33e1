// imm: the interacting-multiple-model road-state estimator. Its probabilities
// are probabilities; on Dugoff truth (the modes' own model) the right mode wins
// with mu near the truth; without evidence the probabilities hold and nothing
// is claimed; on Magic-Formula and other tire families below their limit it
// claims nothing; a road change switches the mode and raises road_change; a
// discontinuity resets; bad samples are skipped; bad options name the key.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numeric>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/imm.h"
#include "estimators/registry.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

using testing::DugoffSweep;

int Top(const MuEstimate& e) {
  const auto& p = *e.road_p;
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

void CheckProbabilities(const MuEstimate& e) {
  if (e.status == MuStatus::kNoData) {  // before the first usable sample: nothing to report yet
    ASSERT_FALSE(e.mu);
    return;
  }
  ASSERT_TRUE(e.road_p);
  double sum = 0;
  for (double p : *e.road_p) {
    ASSERT_GE(p, 0.0);
    ASSERT_LE(p, 1.0);
    sum += p;
  }
  ASSERT_NEAR(sum, 1.0, 1e-12);  // normalised every update, rounding only
  if (e.mu) {
    ASSERT_TRUE(std::isfinite(*e.mu));
    ASSERT_TRUE(e.mu_lower && e.mu_upper);
    ASSERT_LE(*e.mu_lower, *e.mu);
    ASSERT_GE(*e.mu_upper, *e.mu);
  }
}

// Dugoff truth at each nominal road, strongly excited (slip up to 0.15 rad:
// the tire slides on every road): the right mode wins and mu is within 0.05
// (noise-free, so the mode's EKF converges on the truth; 0.05 leaves room for
// its random walk).
TEST(Imm, DugoffTruthRightModeWinsAtEveryNominalRoad) {
  for (double mu : {0.9, 0.6, 0.2, 0.05}) {
    auto est = CreateImm({});  // imm's own claims, before the claim guard (its intervals are wider than 0.2 on the plateau: tests/test_estimator_conformance.cc)
    MuEstimate e;
    for (const auto& s : DugoffSweep({.mu = mu, .samples = 6000, .alpha_amp_rad = 0.15})) {
      e = est->Update(s);
      CheckProbabilities(e);
    }
    ASSERT_EQ(e.status, MuStatus::kConverged) << mu;
    EXPECT_EQ(Top(e), RoadClassIndex(mu)) << mu;
    EXPECT_GE((*e.road_p)[static_cast<std::size_t>(RoadClassIndex(mu))], 0.9) << mu;
    EXPECT_NEAR(*e.mu, mu, 0.05) << mu;
    EXPECT_LE(*e.mu_lower, mu + 1e-9);
    EXPECT_GE(*e.mu_upper, mu - 1e-9);
  }
}

// With 40 N noise on the forces the same holds (noise_n 30 N is the default,
// the model-error term dominates on these forces).
TEST(Imm, DugoffTruthWithNoise) {
  for (double mu : {0.9, 0.6, 0.2}) {
    auto est = CreateImm({});  // imm's own claims, before the claim guard (its intervals are wider than 0.2 on the plateau: tests/test_estimator_conformance.cc)
    MuEstimate e;
    for (const auto& s : DugoffSweep({.mu = mu, .samples = 6000, .alpha_amp_rad = 0.15, .fy_noise_n = 40, .seed = 3})) {
      e = est->Update(s);
      CheckProbabilities(e);
    }
    ASSERT_EQ(e.status, MuStatus::kConverged) << mu;
    EXPECT_EQ(Top(e), RoadClassIndex(mu)) << mu;
    EXPECT_NEAR(*e.mu, mu, 0.05) << mu;
  }
}

// Below half the grip no mode can tell dry from wet: never converged, the
// bound is below the truth, and dry and wet keep equal shares (the modes below
// the observed force are ruled out, which is evidence, but not between them).
TEST(Imm, UnexcitedNeverConverges) {
  auto est = CreateEstimator("imm");
  MuEstimate e;
  for (const auto& s : DugoffSweep({.mu = 0.9, .samples = 6000, .alpha_amp_rad = testing::LinearAmplitude(0.9)})) {
    e = est->Update(s);
    CheckProbabilities(e);
    ASSERT_NE(e.status, MuStatus::kConverged);
    if (e.status == MuStatus::kNoData) continue;
    ASSERT_TRUE(e.mu_lower);
    ASSERT_LE(*e.mu_lower, 0.9);
  }
  EXPECT_EQ(e.status, MuStatus::kLowerBound);
  const auto& p = *e.road_p;
  EXPECT_NEAR(p[0], p[1], 1e-6);
  // Ice (below the force seen) is ruled out; snow is not: at 45 % of dry grip
  // the force is 0.28 Fz, which a snow road at 0.4 gives in the transition of
  // its curve, where tire families differ by more than the gap.
  EXPECT_LT(p[3], 0.01);
  EXPECT_GE(p[0] + 1e-9, p[2]);
}

// Nearly straight driving (every mode, even ice at its top, predicts the
// linear tire): no sample is evidence, so the prior stays exactly.
TEST(Imm, NoEvidenceKeepsThePrior) {
  auto est = CreateEstimator("imm");
  for (const auto& s : DugoffSweep({.mu = 0.6, .samples = 4000, .alpha_amp_rad = 0.3 * testing::LinearAmplitude(0.05)})) {
    const MuEstimate e = est->Update(s);
    if (e.status == MuStatus::kNoData) continue;
    CheckProbabilities(e);
    ASSERT_NE(e.status, MuStatus::kConverged);
    for (double p : *e.road_p) ASSERT_EQ(p, 0.25);
  }
}

// After evidence, a stretch without it keeps the probabilities where the last
// evidence left them, for the claim memory's distance (50 m; no speed in these
// samples: 15 m/s, 3.3 s); past it the claim expires: the road class is no
// longer known (uniform probabilities) and only what the quiet samples show
// remains (estimators/claim_memory.h).
TEST(Imm, ProbabilitiesHoldAfterTheLastEvidence) {
  auto est = CreateEstimator("imm");
  MuEstimate e;
  for (const auto& s : DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15})) e = est->Update(s);
  ASSERT_EQ(e.status, MuStatus::kConverged);
  const auto last = *e.road_p;
  const auto quiet = DugoffSweep({.mu = 0.6, .samples = 4000, .alpha_amp_rad = 0.3 * testing::LinearAmplitude(0.05), .t0_s = 6000 / 426.0});
  int converged = 0, expired = 0, first_expired = -1;
  for (std::size_t i = 0; i < quiet.size(); ++i) {
    e = est->Update(quiet[i]);
    CheckProbabilities(e);
    if (e.claim_expired) {
      if (first_expired < 0) first_expired = static_cast<int>(i);
      ++expired;
      ASSERT_NE(e.status, MuStatus::kConverged);
      for (double p : *e.road_p) ASSERT_EQ(p, 0.25);
      continue;
    }
    ASSERT_LT(expired, 1) << "a claim came back without evidence at " << i;
    for (int j = 0; j < 4; ++j) ASSERT_EQ((*e.road_p)[static_cast<std::size_t>(j)], last[static_cast<std::size_t>(j)]);
    converged += e.status == MuStatus::kConverged;
  }
  EXPECT_LE(converged, 2000);  // at most one hold after the last evidence
  // The memory is 50 m at 15 m/s = 1420 samples; the last evidence lies up to
  // a sweep's half period (under 1 s) before the quiet stretch.
  EXPECT_GT(first_expired, 1420 - 426);
  EXPECT_LE(first_expired, 1421);
  EXPECT_EQ(expired, static_cast<int>(quiet.size()) - first_expired);
  EXPECT_NE(e.status, MuStatus::kConverged);
}

// A road change wet -> ice: the ice mode wins and road_change fires, once,
// after the change and not before.
TEST(Imm, RoadChangeWetToIce) {
  auto est = CreateEstimator("imm");
  const auto wet = DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15});
  const auto ice = DugoffSweep({.mu = 0.05, .samples = 6000, .alpha_amp_rad = 0.15, .t0_s = 6000 / 426.0});
  MuEstimate e;
  for (const auto& s : wet) {
    e = est->Update(s);
    ASSERT_FALSE(e.road_change);
  }
  ASSERT_EQ(Top(e), 1);
  int changes = 0;
  long first_change = -1;
  for (std::size_t i = 0; i < ice.size(); ++i) {
    e = est->Update(ice[i]);
    CheckProbabilities(e);
    if (e.road_change) {
      ++changes;
      if (first_change < 0) first_change = static_cast<long>(i);
    }
  }
  EXPECT_EQ(changes, 1);
  EXPECT_GE(first_change, 0);
  EXPECT_LT(first_change, 400);  // within the first sweep period (0.94 s)
  ASSERT_EQ(e.status, MuStatus::kConverged);
  EXPECT_EQ(Top(e), 3);
  EXPECT_NEAR(*e.mu, 0.05, 0.05);
  std::cout << fmt::format("[ imm ] wet -> ice: road_change after {} samples\n", first_change);
}

// A discontinuity forgets everything: the prior again, as after Reset.
TEST(Imm, DiscontinuityResets) {
  auto est = CreateEstimator("imm");
  MuEstimate e;
  for (const auto& s : DugoffSweep({.mu = 0.2, .samples = 6000, .alpha_amp_rad = 0.15})) e = est->Update(s);
  ASSERT_EQ(e.status, MuStatus::kConverged);
  // A gentle sample, the linear tire's force: with the prior every mode, even
  // ice at 0.05 (slip demand C tan(a) / Fz = 0.0225 < mu / 2), predicts it.
  TireSample s{20.0, -60000 * std::tan(0.0015), 4000, 0.0015, 60000};
  s.discontinuity = true;
  e = est->Update(s);
  CheckProbabilities(e);
  EXPECT_EQ(e.status, MuStatus::kLowerBound);
  EXPECT_EQ(e.samples_used, 1u);
  for (double p : *e.road_p) EXPECT_EQ(p, 0.25);
}

// Unusable samples change nothing and are counted; no NaN comes out.
TEST(Imm, SkipsNonFiniteSamples) {
  auto est = CreateEstimator("imm");
  EXPECT_EQ(est->Update({0, NAN, 4000, 0.02, 60000}).status, MuStatus::kNoData);
  const auto data = DugoffSweep({.mu = 0.6, .samples = 6000, .alpha_amp_rad = 0.15});
  MuEstimate e, before;
  std::size_t bad = 1;
  for (std::size_t i = 0; i < data.size(); ++i) {
    before = est->Update(data[i]);
    bad += !IsUsable(data[i], ImmOptions{}.alpha_min_rad);  // the sweep's own zero crossings
    if (i % 7 == 0) {
      for (const TireSample& b : {TireSample{0, NAN, 4000, 0.02, 60000}, TireSample{0, -500, INFINITY, 0.02, 60000},
                                  TireSample{0, -500, 4000, NAN, 60000}, TireSample{0, -500, 4000, 0.02, 60000, false, NAN}}) {
        e = est->Update(b);
        ++bad;
        CheckProbabilities(e);
        // Before the first usable sample there is no road_p to compare: the
        // optionals must agree on presence before their values are read.
        ASSERT_EQ(e.road_p.has_value(), before.road_p.has_value());
        if (e.road_p) {
          ASSERT_EQ(*e.road_p, *before.road_p);
        }
        ASSERT_EQ(e.status, before.status);
        ASSERT_EQ(e.mu.has_value(), before.mu.has_value());
        if (e.mu) {
          ASSERT_EQ(*e.mu, *before.mu);
        }
      }
    }
  }
  EXPECT_EQ(e.samples_skipped, bad);
  ASSERT_EQ(e.status, MuStatus::kConverged);
  EXPECT_NEAR(*e.mu, 0.6, 0.05);
}

TEST(Imm, OptionErrorsNameTheKey) {
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{{"sojourn_s", "-1"},
                                                                                  {"p_converged", "0.3"},
                                                                                  {"mu_wet", "0.9"},
                                                                                  {"model_error", "1.5"},
                                                                                  {"hold_samples", "0"},
                                                                                  {"k_min", "1.2"},
                                                                                  {"evidence_z", "0"}}) {
    try {
      CreateEstimator("imm", {{key, value}});
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(CreateEstimator("imm", {{"sojourn", "10"}}), InputError);
  EXPECT_NO_THROW(CreateEstimator("imm", {{"sojourn_s", "30"}, {"model_error", "0.15"}}));
}

// Real tires below their limit: the 60 km/h chicane on a dry road (about half
// the grip) on the tire families of the cross-tire suite, truth and measured
// forces: no claim at all.
TEST(Imm, DryChicaneAcrossTireFamiliesClaimsNothing) {
  for (const char* tire : {"mf_default", "tmeasy_car", "mf_peaky", "mf_early_bend", "brush"}) {
    SimulationConfig cfg;
    cfg.scenario = "chicane";
    cfg.roads = {ParseRoadState("dry", "test")};
    cfg.seed = 11;
    SelectTire(cfg, tire, "test");
    SelectVehicle(cfg, "midsize", "test");
    const Dataset ds = Simulate(cfg);
    for (const char* forces : {"true_", ""}) {
      for (int w : {kFL, kRL}) {
        auto est = CreateEstimator("imm");
        int converged = 0, wrong = 0;
        for (const auto& s : TireSamplesFromColumns(ds, forces, w)) {
          const MuEstimate e = est->Update(s);
          CheckProbabilities(e);
          converged += e.status == MuStatus::kConverged;
          wrong += e.status == MuStatus::kConverged && RoadStateIndex(e) != 0;
        }
        EXPECT_EQ(converged, 0) << tire << " " << forces << " " << kWheelNames[w];
        EXPECT_EQ(wrong, 0) << tire << " " << forces << " " << kWheelNames[w];
      }
    }
  }
}

// Near the limit on those families (a circle ramp on a wet road): where imm
// claims, the class is wet and mu within 0.15.
TEST(Imm, WetCircleAcrossTireFamilies) {
  for (const char* tire : {"mf_default", "tmeasy_car", "mf_peaky", "mf_early_bend", "brush"}) {
    SimulationConfig cfg;
    cfg.scenario = "circle";
    cfg.roads = {ParseRoadState("wet", "test")};
    cfg.scenario_params["duration_s"] = 30.0;
    cfg.seed = 12;
    SelectTire(cfg, tire, "test");
    SelectVehicle(cfg, "midsize", "test");
    const Dataset ds = Simulate(cfg);
    for (const char* forces : {"true_", ""}) {
      auto est = CreateEstimator("imm");
      const auto mu = TrueMu(ds, kFL);
      const auto samples = TireSamplesFromColumns(ds, forces, kFL);
      int converged = 0, wrong = 0;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const MuEstimate e = est->Update(samples[i]);
        CheckProbabilities(e);
        if (e.status != MuStatus::kConverged) continue;
        ++converged;
        wrong += RoadStateIndex(e) != RoadClassIndex(mu[i]) || std::abs(*e.mu - mu[i]) > 0.15;
      }
      std::cout << fmt::format("[ imm ] wet circle, {} {}: {} converged of {}, {} wrong\n", tire, *forces ? "truth" : "measured",
                               converged, samples.size(), wrong);
      EXPECT_EQ(wrong, 0) << tire << " " << forces;
    }
  }
}

// The paper's data: the 60 km/h chicane on dry, wet, snow and ice,
// concatenated, truth forces, front-left. Observable samples: the truth's peak
// combined utilisation over the trailing 2000 samples >= 0.6. Snow and ice
// reach their plateau (utilisation ~1) and are named on at least 75 % of their
// observable samples. Wet peaks at ~0.75 utilisation, in the transition of
// both the wet and the dry mode's curve, where tire families differ by more
// than the two predictions do: imm abstains there (no claim), which costs
// accuracy but is no wrong claim. A wrong claim (converged, wrong class) only
// comes as the detection delay after a road change (at most 300 samples).
TEST(Imm, PaperChicaneRoadStateAccuracy) {
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  for (const char* r : {"dry", "wet", "snow", "ice"}) cfg.roads.push_back(ParseRoadState(r, "test"));
  cfg.mode = RoadMode::kConcat;
  cfg.seed = 1;
  const Dataset ds = Simulate(cfg);
  const auto samples = TireSamplesFromColumns(ds, "true_", kFL);
  const auto mu = TrueMu(ds, kFL);
  const auto& fx = ds.Get("true_fx_fl");
  const auto& fy = ds.Get("true_fy_fl");
  const auto& fz = ds.Get("true_fz_fl");
  std::vector<double> util(samples.size());
  for (std::size_t i = 0; i < util.size(); ++i) util[i] = std::hypot(fx[i], fy[i]) / (mu[i] * fz[i]);
  auto est = CreateEstimator("imm");
  std::array<std::size_t, kRoadClasses> observable{}, right{};
  std::size_t wrong = 0, wrong_late = 0, changes = 0;
  long long since_change = 1 << 30;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const MuEstimate e = est->Update(samples[i]);
    CheckProbabilities(e);
    changes += e.road_change;
    since_change = i > 0 && mu[i] != mu[i - 1] ? 0 : since_change + 1;
    double peak = 0;
    for (std::size_t j = i >= 1999 ? i - 1999 : 0; j <= i; ++j) peak = std::max(peak, util[j]);
    const int truth = RoadClassIndex(mu[i]);
    const int state = RoadStateIndex(e);
    if (peak >= 0.6) {
      ++observable[static_cast<std::size_t>(truth)];
      right[static_cast<std::size_t>(truth)] += state == truth;
    }
    if (e.status == MuStatus::kConverged && state != truth) {
      ++wrong;
      wrong_late += since_change > 300;
    }
  }
  const std::size_t all_observable = std::accumulate(observable.begin(), observable.end(), std::size_t{0});
  const std::size_t all_right = std::accumulate(right.begin(), right.end(), std::size_t{0});
  const double accuracy = static_cast<double>(all_right) / static_cast<double>(std::max<std::size_t>(all_observable, 1));
  std::cout << fmt::format("[ imm ] paper chicane: {} observable samples of {}, road state right on {} ({:.3f}; wet {}/{}, snow {}/{}, ice {}/{}); "
                           "{} wrong claims, {} of them later than 300 samples after a change; {} road changes\n",
                           all_observable, samples.size(), all_right, accuracy, right[1], observable[1], right[2], observable[2], right[3],
                           observable[3], wrong, wrong_late, changes);
  ::testing::Test::RecordProperty("road_state_accuracy", std::to_string(accuracy));
  EXPECT_GT(all_observable, 10000u);
  EXPECT_GE(right[2], 0.75 * static_cast<double>(observable[2]));
  EXPECT_GE(right[3], 0.75 * static_cast<double>(observable[3]));
  EXPECT_EQ(wrong_late, 0u);
}

}  // namespace
}  // namespace mubench
