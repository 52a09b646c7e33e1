// Suite instances (benchmarks/harness/suite.h, InstanceOf): `instances: N`
// expands an entry into N datasets whose perturbations depend on (seed, k)
// only; instance 0 is the entry as written.
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "core/error.h"

namespace mubench {
namespace {

Suite Parse(const std::string& datasets) {
  return ParseSuite("name: t\ndescription: t\nforces: [truth]\nestimators:\n  - {name: lm}\ndatasets:\n" + datasets, "test.yaml");
}

// The error a suite with these dataset entries gives ("no error" when none).
std::string ErrorOf(const std::string& datasets) {
  try {
    Parse(datasets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SuiteInstances, ExpandInstanceZeroAsWritten) {
  const Suite s = Parse("  - {label: c, scenario: chicane, roads: [dry, wet, 0.3], mode: concat, seed: 5, instances: 3, params: {speed_kmh: 50}}\n");
  ASSERT_EQ(s.datasets.size(), 3u);
  EXPECT_EQ(s.datasets[0].label, "c");
  EXPECT_EQ(s.datasets[1].label, "c#1");
  EXPECT_EQ(s.datasets[2].label, "c#2");
  const SuiteDataset& d0 = s.datasets[0];
  EXPECT_EQ(d0.instance, 0);
  EXPECT_EQ(d0.instance_of, "c");
  EXPECT_EQ(d0.seed, 5u);
  EXPECT_TRUE(d0.road_mu.empty());
  EXPECT_DOUBLE_EQ(d0.params.at("speed_kmh"), 50.0);
  for (int k = 1; k < 3; ++k) {
    const SuiteDataset& d = s.datasets[static_cast<std::size_t>(k)];
    EXPECT_EQ(d.instance, k);
    EXPECT_EQ(d.instance_of, "c");
    EXPECT_NE(d.seed, 5u);  // its own sensor noise
    // Speed within +-10 % of the written 50 km/h, amplitude within +-15 % of the default 1.25 m.
    EXPECT_NEAR(d.params.at("speed_kmh"), 50.0, 5.0 + 1e-12);
    EXPECT_NEAR(d.params.at("amplitude_m"), 1.25, 0.1875 + 1e-12);
    ASSERT_EQ(d.road_mu.size(), 3u);
    EXPECT_GE(d.road_mu[0], 0.8);
    EXPECT_LE(d.road_mu[0], 1.1);
    EXPECT_GE(d.road_mu[1], 0.45);
    EXPECT_LE(d.road_mu[1], 0.7);
    EXPECT_TRUE(std::isnan(d.road_mu[2]));  // a road given as a number keeps it
  }
  EXPECT_NE(s.datasets[1].seed, s.datasets[2].seed);
}

TEST(SuiteInstances, InstanceKIsTheSameWhateverN) {
  const Suite a = Parse("  - {label: c, scenario: slalom, roads: [snow], seed: 9, instances: 3}\n");
  const Suite b = Parse("  - {label: c, scenario: slalom, roads: [snow], seed: 9, instances: 7}\n");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.datasets[k].label, b.datasets[k].label);
    EXPECT_EQ(a.datasets[k].seed, b.datasets[k].seed);
    EXPECT_EQ(a.datasets[k].params, b.datasets[k].params);
    EXPECT_EQ(a.datasets[k].road_mu.size(), b.datasets[k].road_mu.size());
    for (std::size_t r = 0; r < a.datasets[k].road_mu.size(); ++r) EXPECT_EQ(a.datasets[k].road_mu[r], b.datasets[k].road_mu[r]);
  }
  // Another seed, other instances.
  const Suite c = Parse("  - {label: c, scenario: slalom, roads: [snow], seed: 10, instances: 3}\n");
  EXPECT_NE(c.datasets[1].seed, a.datasets[1].seed);
}

TEST(SuiteInstances, ErrorsNameTheKey) {
  EXPECT_NE(ErrorOf("  - {label: f, file: logs/x, instances: 2}\n").find("'file' and 'instances' exclude each other"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 0}\n").find("key 'instances': expected a whole number from 1 to 1000"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2.5}\n").find("key 'instances'"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2}\n  - {label: 'c#1', scenario: chicane}\n").find("used twice"),
            std::string::npos);
}

TEST(SuiteInstances, TireShapeWithinItsFamilysRanges) {
  // Each family's shape keys around the tire as named (docs/tires.md,
  // "Instances"); Dugoff has none.
  const Suite s = Parse(
      "  - {label: mf, scenario: chicane, roads: [dry], seed: 5, instances: 6}\n"
      "  - {label: peaky, scenario: chicane, roads: [dry], seed: 5, tire: mf_peaky, instances: 6}\n"
      "  - {label: tm, scenario: chicane, roads: [dry], seed: 5, tire: tmeasy_car, instances: 6}\n"
      "  - {label: br, scenario: chicane, roads: [dry], seed: 5, tire: brush, instances: 6}\n"
      "  - {label: du, scenario: chicane, roads: [dry], seed: 5, tire: dugoff, instances: 6}\n");
  for (const auto& d : s.datasets) {
    if (d.instance == 0) {
      EXPECT_TRUE(d.tire_params.empty()) << d.label;
      continue;
    }
    const std::string of = d.instance_of;
    if (of == "mf") {
      ASSERT_EQ(d.tire_params.size(), 4u);
      EXPECT_NEAR(d.tire_params.at("mf_shape_lateral"), 1.3, 0.1 + 1e-12);
      EXPECT_NEAR(d.tire_params.at("mf_curvature_lateral"), -0.5, 0.3 + 1e-12);
      EXPECT_NEAR(d.tire_params.at("mf_shape_longitudinal"), 1.65, 0.1 + 1e-12);
    } else if (of == "peaky") {
      EXPECT_NEAR(d.tire_params.at("mf_shape_lateral"), 1.7, 0.1 + 1e-12);  // around the preset, not the default
      EXPECT_NEAR(d.tire_params.at("mf_curvature_lateral"), -2.0, 0.3 + 1e-12);
    } else if (of == "tm") {
      ASSERT_EQ(d.tire_params.size(), 6u);
      EXPECT_NEAR(d.tire_params.at("tm_peak_slip_lateral"), 0.20, 0.03 + 1e-12);
      EXPECT_NEAR(d.tire_params.at("tm_sliding_ratio_lateral"), 0.95, 0.03 + 1e-12);
      EXPECT_GT(d.tire_params.at("tm_sliding_slip_lateral"), d.tire_params.at("tm_peak_slip_lateral"));
    } else if (of == "br") {
      ASSERT_EQ(d.tire_params.size(), 1u);
      EXPECT_GE(d.tire_params.at("sliding_friction_ratio"), 0.95);
      EXPECT_LE(d.tire_params.at("sliding_friction_ratio"), 1.0);
    } else if (of == "du") {
      EXPECT_TRUE(d.tire_params.empty());
    }
  }
  // Instances differ from each other.
  EXPECT_NE(s.datasets[1].tire_params.at("mf_shape_lateral"), s.datasets[2].tire_params.at("mf_shape_lateral"));
}

TEST(SuiteInstances, AxesAreChosenAndOneAxisOffLeavesTheOthers) {
  const Suite all = Parse("  - {label: c, scenario: chicane, roads: [dry, ice], mode: concat, seed: 4, instances: 3}\n");
  const Suite some = Parse("  - {label: c, scenario: chicane, roads: [dry, ice], mode: concat, seed: 4, instances: 3, instance_axes: [road_mu, vehicle]}\n");
  for (std::size_t k = 1; k < 3; ++k) {
    const SuiteDataset& a = all.datasets[k];
    const SuiteDataset& b = some.datasets[k];
    // The vehicle axis is off unless asked for.
    EXPECT_TRUE(a.vehicle_mismatch.empty());
    ASSERT_EQ(b.vehicle_mismatch.size(), 3u);
    EXPECT_LE(std::abs(b.vehicle_mismatch.at("mass")), 0.05);
    EXPECT_LE(std::abs(b.vehicle_mismatch.at("cornering_stiffness")), 0.10);
    EXPECT_LE(std::abs(b.vehicle_mismatch.at("cg_position")), 0.05);
    // Off: the entry's noise seed, speed and tire; on: the same draws as with every axis.
    EXPECT_EQ(b.seed, 4u);
    EXPECT_TRUE(b.params.empty());
    EXPECT_TRUE(b.tire_params.empty());
    ASSERT_EQ(b.road_mu.size(), 2u);
    EXPECT_EQ(b.road_mu, a.road_mu);
  }
}

TEST(SuiteInstances, AxesErrorsNameTheKey) {
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2, instance_axes: [wind]}\n").find("key 'instance_axes': unknown axis 'wind'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2, instance_axes: [tire, tire]}\n").find("given twice"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instance_axes: [tire]}\n").find("needs 'instances'"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2, instance_axes: tire}\n").find("expected a list"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: c, scenario: chicane, instances: 2, instance_axes: []}\n").find("expected at least one axis"), std::string::npos);
  EXPECT_NE(ErrorOf("  - {label: f, file: logs/x, instance_axes: [tire]}\n").find("exclude each other"), std::string::npos);
}

TEST(SuiteInstances, TheSimulationUsesWhatTheInstanceDrew) {
  const Suite s = Parse("  - {label: c, scenario: chicane, roads: [wet], seed: 4, tire: mf_peaky, instances: 2, "
                        "instance_axes: [road_mu, tire, vehicle], params: {duration_s: 2}}\n");
  const SuiteDataset& d = s.datasets[1];
  const Dataset ds = BuildSuiteDataset(d);
  const auto& src = ds.meta.source;
  ASSERT_TRUE(src.contains("tire_params"));
  for (const auto& [k, v] : d.tire_params) EXPECT_DOUBLE_EQ(src["tire_params"][k].get<double>(), v) << k;
  // No longer the preset as named: the dataset names the family.
  EXPECT_FALSE(src.contains("tire_preset"));
  EXPECT_EQ(src["tire_model"], "magic_formula");
  ASSERT_TRUE(src.contains("vehicle_mismatch"));
  EXPECT_DOUBLE_EQ(src["vehicle_mismatch"]["mass"].get<double>(), d.vehicle_mismatch.at("mass"));
  ASSERT_FALSE(ds.meta.segments.empty());
  EXPECT_DOUBLE_EQ(ds.meta.segments[0].mu, d.road_mu[0]);
  // Instance 0 is the preset as written.
  const Dataset d0 = BuildSuiteDataset(s.datasets[0]);
  EXPECT_EQ(d0.meta.source["tire_preset"], "mf_peaky");
  EXPECT_FALSE(d0.meta.source.contains("vehicle_mismatch"));
}

TEST(SuiteInstances, TheTestSplitDrawsEveryInstanceAndHoldsOutKinds) {
  const Suite dev = LoadSuite("paper");
  const Suite a = TestSplitOf(dev, 7), b = TestSplitOf(dev, 7), c = TestSplitOf(dev, 8);
  ASSERT_EQ(a.datasets.size(), dev.datasets.size());  // as many instances as dev
  EXPECT_EQ(a.split, "test");
  EXPECT_EQ(a.split_seed_hash, SplitSeedHash(7));
  EXPECT_NE(SplitSeedHash(7), SplitSeedHash(8));
  std::set<std::string> scenarios, tires;
  for (std::size_t k = 0; k < a.datasets.size(); ++k) {
    const SuiteDataset& d = a.datasets[k];
    EXPECT_EQ(d.label, "paper-chicane@test#" + std::to_string(k));
    EXPECT_EQ(d.instance_of, "paper-chicane@test");
    EXPECT_EQ(static_cast<std::size_t>(d.instance), k);
    // Another seed than any dev instance's, the same for the same split seed, another for another.
    for (const auto& x : dev.datasets) EXPECT_NE(d.seed, x.seed);
    EXPECT_EQ(d.seed, b.datasets[k].seed);
    EXPECT_NE(d.seed, c.datasets[k].seed);
    scenarios.insert(d.scenario);
    tires.insert(d.tire);
  }
  // The chicane, the four held-out manoeuvres, and the held-out tires' families.
  for (const char* s : {"chicane", "double_lane_change", "slalom", "sine_steer", "step_steer"}) EXPECT_TRUE(scenarios.count(s)) << s;
  for (const char* t : {"magic_formula", "tmeasy", "brush"}) EXPECT_TRUE(tires.count(t)) << t;
  // A held-out tire keeps its shape as the base of the instance's draw.
  const SuiteDataset* found = nullptr;
  for (const auto& d : a.datasets)
    if (d.tire == "tmeasy") found = &d;
  ASSERT_TRUE(found);
  const SuiteDataset& soft = *found;
  EXPECT_NEAR(soft.tire_params.at("tm_peak_slip_lateral"), 0.26, 0.26 * 0.15 + 1e-12);
  EXPECT_NEAR(soft.tire_params.at("tm_sliding_ratio_lateral"), 0.88, 0.03 + 1e-12);
}

TEST(SuiteInstances, AFewInstancesPerEntryStillMeetTheHeldOutKinds) {
  // tires: 32 entries of 2 instances; each entry starts elsewhere in the cycle.
  const Suite t = TestSplitOf(LoadSuite("tires"), 11);
  std::set<std::string> scenarios;
  std::size_t held_out_tires = 0;
  for (const auto& d : t.datasets) {
    scenarios.insert(d.scenario);
    held_out_tires += d.tire == "magic_formula" || d.tire == "tmeasy" || d.tire == "brush";
  }
  EXPECT_GE(scenarios.size(), 4u);
  EXPECT_GE(held_out_tires, 4u);
}

}  // namespace
}  // namespace mubench
