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
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = dir / ("case" + std::to_string(i++) + ".yaml");
    WriteText(path, text);
    const std::string err = ErrorOf(path);
    EXPECT_NE(err.find(expected), std::string::npos) << "file:\n" << text << "error: " << err << "\nexpected: " << expected;
    EXPECT_EQ(err.rfind(path, 0), 0u) << err;
  }
  EXPECT_NE(ErrorOf(dir / "missing.yaml").find("cannot open file"), std::string::npos);
}

}  // namespace
}  // namespace mubench
