// Tire and vehicle presets where users name them: scenario files and suite
// dataset entries, with errors that name the file, line and column.
#include <gtest/gtest.h>

#include "benchmarks/harness/suite.h"
#include "core/error.h"
#include "datasets/scenario_file.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::TempDir;
using testing::WriteText;

SimulationConfig Load(const TempDir& dir, const std::string& text, const std::string& vehicle = "") {
  const std::string path = dir / "s.yaml";
  WriteText(path, text);
  return LoadSimulationFile(path, vehicle);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioFilePresets, TireByNameOrMapAndKeysRefineThePreset) {
  TempDir dir;
  SimulationConfig c = Load(dir, "scenario: chicane\ntire: mf_peaky\n");
  EXPECT_EQ(c.tire_model, "magic_formula");
  EXPECT_EQ(c.tire_preset, "mf_peaky");
  EXPECT_EQ(c.tire.mf_shape_lateral, 1.7);
  // The preset first, whatever the order: the map's keys refine it.
  c = Load(dir, "scenario: chicane\ntire: {mf_shape_lateral: 1.5, model: mf_peaky, stiffness_scale: 0.9}\n");
  EXPECT_EQ(c.tire.mf_shape_lateral, 1.5);
  EXPECT_EQ(c.tire.mf_curvature_lateral, -2.0);
  EXPECT_EQ(c.tire.stiffness_scale, 0.9);
  c = Load(dir, "scenario: chicane\ntire: {model: tmeasy, tm_sliding_ratio_lateral: 0.9, mu_load_sensitivity: -0.1}\n");
  EXPECT_EQ(c.tire_model, "tmeasy");
  EXPECT_EQ(c.tire_preset, "");
  EXPECT_EQ(c.tire.tm_sliding_ratio_lateral, 0.9);
  EXPECT_EQ(c.tire.mu_load_sensitivity, -0.1);
  c = Load(dir, "scenario: chicane\ntire: {model: brush_static_sliding}\n");
  EXPECT_EQ(c.tire_model, "brush");
  EXPECT_EQ(c.tire.sliding_friction_ratio, 0.8);
}

TEST(ScenarioFilePresets, VehiclePresetWithOverridesOnTop) {
  TempDir dir;
  SimulationConfig c = Load(dir, "vehicle:\n  mass_kg: 2300\nscenario: chicane\nvehicle_preset: suv\nchassis: {drive_share_front: 0.5}\n");
  EXPECT_EQ(c.vehicle_preset, "suv");
  EXPECT_EQ(c.vehicle.mass_kg, 2300.0);
  EXPECT_EQ(c.vehicle.cg_height_m, 0.72);
  EXPECT_EQ(c.chassis.drive_share_front, 0.5);
  // The command line's --vehicle replaces the file's preset; the overrides stay.
  c = Load(dir, "scenario: chicane\nvehicle_preset: suv\nvehicle: {mass_kg: 1200}\n", "compact_fwd");
  EXPECT_EQ(c.vehicle_preset, "compact_fwd");
  EXPECT_EQ(c.vehicle.mass_kg, 1200.0);
  EXPECT_EQ(c.vehicle.cg_to_front_axle_m, 0.95);
}

TEST(ScenarioFilePresets, UnknownNamesAreErrorsWithTheValidOnes) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"scenario: chicane\ntire: slick\n", ":2:7: key 'tire': unknown tire model 'slick'; valid presets and models: mf_default"},
      {"scenario: chicane\ntire: {model: slick}\n", ":2:15: key 'tire.model': unknown tire model 'slick'"},
      {"scenario: chicane\ntire: {model: tmeasy, grip: 1}\n", ":2:23: unknown key 'tire.grip'; valid: "},
      {"scenario: chicane\ntire: {model: brush, sliding_friction_ratio: 1.5}\n", "tire.sliding_friction_ratio: expected a number in (0, 1]"},
      {"scenario: chicane\nvehicle_preset: van\n", ":2:17: key 'vehicle_preset': unknown vehicle 'van'; valid: midsize, compact_fwd, midsize_rwd, suv"},
      {"scenario: chicane\nchassis: {drive_share_front: 2}\n", "key 'chassis.drive_share_front': expected a number in [0, 1]"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string& yaml = text;  // (clang 14 does not capture a structured binding)
    const std::string err = ErrorOf([&] { Load(dir, yaml); });
    EXPECT_NE(err.find(expected), std::string::npos) << text << "error: " << err << "\nexpected: " << expected;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
  EXPECT_NE(ErrorOf([&] { Load(dir, "scenario: chicane\n", "van"); }).find("--vehicle: unknown vehicle 'van'"), std::string::npos);
}

const char* kSuiteHead = "name: t\nestimators:\n  - {name: lm}\ndatasets:\n";

TEST(SuitePresets, DatasetEntriesTakeTireAndVehicle) {
  const Suite s = ParseSuite(std::string(kSuiteHead) +
                                 "  - {label: a, scenario: chicane, roads: [dry], mode: single, tire: mf_peaky, vehicle: suv}\n"
                                 "  - {label: b, scenario: chicane, roads: [dry], mode: single, tire: dugoff}\n",
                             "suite.yaml");
  ASSERT_EQ(s.datasets.size(), 2u);
  EXPECT_EQ(s.datasets[0].tire, "mf_peaky");
  EXPECT_EQ(s.datasets[0].vehicle, "suv");
  EXPECT_EQ(s.datasets[1].tire, "dugoff");
  EXPECT_EQ(s.datasets[1].vehicle, "");
}

TEST(SuitePresets, UnknownNamesAreErrorsNamingFileLineAndColumn) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {label: a, scenario: chicane, tire: slick}\n",
       "suite.yaml:5:41: key 'tire': unknown tire model 'slick'; valid presets and models: mf_default, mf_early_bend"},
      {"  - {label: a, scenario: chicane, vehicle: van}\n", "suite.yaml:5:44: key 'vehicle': unknown vehicle 'van'; valid: midsize, compact_fwd"},
      {"  - {label: a, scenario: chicane, tire: [mf_peaky]}\n", "suite.yaml:5:41: key 'tire': expected a value"},
      {"  - {label: a, file: x, tire: mf_peaky}\n", "'file' and 'tire' exclude each other"},
      {"  - {label: a, file: x, vehicle: suv}\n", "'file' and 'vehicle' exclude each other"},
      {"  - {label: a, tyre: mf_peaky}\n", "unknown dataset key 'tyre'; valid: label, file, map, scenario, roads, mode, seed, noise, drift_scale, tire, vehicle"},
  };
  for (const auto& [entry, expected] : cases) {
    const std::string& line = entry;  // (clang 14 does not capture a structured binding)
    const std::string err = ErrorOf([&] { ParseSuite(std::string(kSuiteHead) + line, "suite.yaml"); });
    EXPECT_NE(err.find(expected), std::string::npos) << entry << "error: " << err << "\nexpected: " << expected;
  }
}

}  // namespace
}  // namespace mubench
