// Scenario files: every key read, every bad key named with its line and column.
#include <gtest/gtest.h>

#include "core/error.h"
#include "datasets/scenario_file.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::TempDir;
using testing::WriteText;

std::string ErrorOf(const std::string& path) {
  try {
    LoadSimulationFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Each file text's error contains its expected part and starts with the file's path.
void ExpectErrors(const TempDir& dir, const std::vector<std::pair<std::string, std::string>>& cases) {
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = dir / ("case" + std::to_string(i++) + ".yaml");
    WriteText(path, text);
    const std::string err = ErrorOf(path);
    EXPECT_NE(err.find(expected), std::string::npos) << "file:\n" << text << "error: " << err << "\nexpected: " << expected;
    EXPECT_EQ(err.rfind(path, 0), 0u) << err;
  }
}

TEST(ScenarioFile, ReadsEverySection) {
  TempDir dir;
  WriteText(dir / "s.yaml", R"(scenario: slalom
params: {speed_kmh: 40, cones: 6}
roads: [dry, 0.4]
mode: continuous
seed: 7
rate_hz: 200
noise: none
name: my-slalom
vehicle: {mass_kg: 1600, cg_height_m: 0.6}
chassis: {wheel_inertia_kgm2: 1.2}
tire: {model: brush, stiffness_scale: 0.9}
driver: {preview_time_s: 0.7}
sensors: {ay: {sigma: 0.1, bias: 0.0}}
)");
  const SimulationConfig c = LoadSimulationFile(dir / "s.yaml");
  EXPECT_EQ(c.scenario, "slalom");
  EXPECT_DOUBLE_EQ(c.scenario_params.at("cones"), 6);
  ASSERT_EQ(c.roads.size(), 2u);
  EXPECT_DOUBLE_EQ(c.roads[1].mu, 0.4);
  EXPECT_EQ(c.mode, RoadMode::kContinuous);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_DOUBLE_EQ(c.rate_hz, 200);
  EXPECT_FALSE(c.noise);
  EXPECT_EQ(c.name, "my-slalom");
  EXPECT_DOUBLE_EQ(c.vehicle.mass_kg, 1600);
  EXPECT_DOUBLE_EQ(c.chassis.wheel_inertia_kgm2, 1.2);
  EXPECT_EQ(c.tire_model, "brush");
  EXPECT_DOUBLE_EQ(c.tire.stiffness_scale, 0.9);
  EXPECT_DOUBLE_EQ(c.driver.preview_time_s, 0.7);
  EXPECT_DOUBLE_EQ(c.sensors.ay.sigma, 0.1);
}

TEST(ScenarioFile, ReadsStretchesAtGivenDistances) {
  TempDir dir;
  WriteText(dir / "s.yaml", R"(scenario: chicane
stretches:
  - {road: dry}
  - {at_m: 150, road: ice}
  - {at_m: 170, road: 0.4, mu_right: 0.9}
  - {at_m: 300.5, road: dry}
distance_m: 500
)");
  const SimulationConfig c = LoadSimulationFile(dir / "s.yaml");
  EXPECT_EQ(c.mode, RoadMode::kContinuous);
  ASSERT_EQ(c.roads.size(), 4u);
  EXPECT_EQ(c.roads[1].name, "ice");
  EXPECT_DOUBLE_EQ(c.roads[2].mu, 0.4);
  EXPECT_EQ(c.road_start_m, (std::vector<double>{0, 150, 170, 300.5}));
  EXPECT_EQ(c.mu_right, (std::vector<double>{0.9, 0.05, 0.9, 0.9}));  // the stretch's own mu where not given
  EXPECT_DOUBLE_EQ(c.distance_m, 500);
  // Without any mu_right, none; mode continuous may be said.
  WriteText(dir / "t.yaml", "scenario: chicane\nmode: continuous\nstretches: [{road: wet}, {at_m: 10, road: snow}]\n");
  const SimulationConfig t = LoadSimulationFile(dir / "t.yaml");
  EXPECT_TRUE(t.mu_right.empty());
  EXPECT_DOUBLE_EQ(t.distance_m, 0);
}

TEST(ScenarioFile, StretchErrorsNameFileLineColumnAndKey) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scenario: chicane\nstretches: dry\n", ":2:12: key 'stretches': expected a list of stretches"},
      {"scenario: chicane\nstretches: []\n", ":2:12: key 'stretches': expected a list"},
      {"scenario: chicane\nstretches: [dry]\n", ":2:13: key 'stretches[0]': expected a map"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: 150, road: mud}]\n", ":2:44: key 'stretches[1].road': expected dry, wet, snow, ice"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: 150, road: 2.5}]\n", ":2:44: key 'stretches[1].road'"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: 150, road: 0}]\n", "key 'stretches[1].road'"},
      {"scenario: chicane\nstretches: [{road: dry}, {road: ice}]\n", ":2:26: key 'stretches[1].at_m': required key is missing"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: 150, road: ice}, {at_m: 150, road: dry}]\n",
       ":2:57: key 'stretches[2].at_m': expected a distance beyond the previous stretch's 150 m, found 150"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: -5, road: ice}]\n", "key 'stretches[1].at_m': expected a distance beyond"},
      {"scenario: chicane\nstretches: [{at_m: 10, road: dry}]\n", ":2:20: key 'stretches[0].at_m': the first stretch starts at 0 m"},
      {"scenario: chicane\nstretches: [{at_m: 0}]\n", ":2:13: key 'stretches[0].road': required key is missing"},
      {"scenario: chicane\nstretches: [{road: dry, at: 3}]\n", ":2:25: unknown key 'stretches[0].at'; valid: at_m, road, mu_right"},
      {"scenario: chicane\nstretches: [{road: dry, mu_right: 3}]\n", ":2:35: key 'stretches[0].mu_right': expected a friction in (0, 2]"},
      {"scenario: chicane\nstretches: [{road: dry, mu_right: x}]\n", "key 'stretches[0].mu_right': expected a number"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: far, road: ice}]\n", "key 'stretches[1].at_m': expected a number, found 'far'"},
      {"scenario: chicane\nroads: [dry]\nstretches: [{road: dry}]\n", ":2:8: key 'roads': 'stretches' gives the roads"},
      {"scenario: chicane\nmu_right: [0.2]\nstretches: [{road: dry}]\n", ":2:11: key 'mu_right': with 'stretches'"},
      {"scenario: chicane\nmode: concat\nstretches: [{road: dry}]\n", ":2:7: key 'mode': 'stretches' make one continuous drive"},
      {"scenario: chicane\nstretches: [{road: dry}, {at_m: 150, road: ice}]\ndistance_m: 100\n",
       ":3:13: key 'distance_m': expected a length beyond the last stretch's start (150 m)"},
      {"scenario: chicane\ndistance_m: 100\n", ":2:13: key 'distance_m': needs 'stretches'"},
      {"scenario: chicane\nstretches: [{road: dry}]\ndistance_m: -1\n", ":3:13: key 'distance_m': expected a positive length"},
  };
  ExpectErrors(dir, cases);
}

TEST(ScenarioFile, ErrorsNameFileLineAndColumn) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scenario: chicane\nspeed: 3\n", ":2:1: unknown key 'speed'"},
      {"scenario: hairpin\n", ":1:11: key 'scenario': unknown scenario 'hairpin'"},
      {"scenario: chicane\nparams: {speed_kmh: fast}\n", ":2:21: key 'params.speed_kmh': expected a number, found 'fast'"},
      {"scenario: chicane\nparams: {wavelength: 3}\n", "scenario 'chicane': unknown parameter 'wavelength'"},
      {"scenario: chicane\nvehicle:\n  mass: 3\n", ":3:3: vehicle: unknown vehicle key 'mass'"},
      {"scenario: chicane\ntire: {model: pacejka}\n", ":2:15: key 'tire.model': unknown tire model 'pacejka'"},
      {"scenario: chicane\nroads: [dry, mud]\n", ":2:14: expected dry, wet, snow, ice or a friction coefficient"},
      {"scenario: chicane\nsensors: {gyro: {sigma: 1}}\n", ":2:11: unknown key 'sensors.gyro'"},
      {"scenario: chicane\nnoise: loud\n", ":2:8: key 'noise': expected default, realistic or none"},
      {"scenario: [chicane\n", "invalid YAML"},
      {"params: {}\n", "key 'scenario': required key is missing"},
  };
  ExpectErrors(dir, cases);
  EXPECT_NE(ErrorOf(dir / "missing.yaml").find("cannot open file"), std::string::npos);
}

}  // namespace
}  // namespace mubench
