// Suite instances (benchmarks/harness/suite.h, InstanceOf): `instances: N`
// expands an entry into N datasets whose perturbations depend on (seed, k)
// only; instance 0 is the entry as written.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "benchmarks/harness/suite.h"
#include "core/error.h"

namespace mubench {
namespace {

Suite Parse(const std::string& datasets) {
  return ParseSuite("name: t\ndescription: t\nforces: [truth]\nestimators:\n  - {name: lm}\ndatasets:\n" + datasets, "test.yaml");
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
  auto message = [](const std::string& ds) {
    try {
      Parse(ds);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("  - {label: f, file: logs/x, instances: 2}\n").find("'file' and 'instances' exclude each other"), std::string::npos);
  EXPECT_NE(message("  - {label: c, scenario: chicane, instances: 0}\n").find("key 'instances': expected a whole number from 1 to 1000"),
            std::string::npos);
  EXPECT_NE(message("  - {label: c, scenario: chicane, instances: 2.5}\n").find("key 'instances'"), std::string::npos);
  EXPECT_NE(message("  - {label: c, scenario: chicane, instances: 2}\n  - {label: 'c#1', scenario: chicane}\n").find("used twice"),
            std::string::npos);
}

}  // namespace
}  // namespace mubench
