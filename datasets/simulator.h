#pragma once
// The simulator: scenario + vehicle + tire truth + driver + road + sensors ->
// a dataset with sensor, tire-level and true_* columns.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/tire_model.h"
#include "core/vehicle_params.h"
#include "datasets/driver.h"
#include "datasets/road.h"
#include "datasets/sensors.h"
#include "datasets/vehicle_model.h"

namespace mubench {

enum class RoadMode {
  kSingle,      ///< one road
  kConcat,      ///< one run per road, joined in time (the seed's protocol)
  kContinuous,  ///< one drive whose road changes under the car at equal distances
};

struct SimulationConfig {
  std::string scenario = "chicane";
  std::map<std::string, double> scenario_params;  ///< overrides of the scenario's defaults
  std::vector<RoadState> roads = {{"dry", 0.9}};
  /// Optional mu-split: friction under the right-hand wheels per road (same length as roads).
  std::vector<double> mu_right;
  RoadMode mode = RoadMode::kSingle;
  VehicleParams vehicle;
  ChassisParams chassis;
  std::string tire_model = "magic_formula";
  TireParams tire;  ///< shape and load sensitivity; C_alpha and Fz0 come from the vehicle
  /// Load sensitivity: when unset, the Magic Formula is load dependent and
  /// Dugoff and brush are not (so an estimator assuming them can be exact).
  std::optional<double> load_sensitivity_p;
  DriverOptions driver;
  SensorOptions sensors;
  bool noise = true;
  double rate_hz = 426.0;               ///< output sample rate
  double min_internal_rate_hz = 1000.0; ///< integration runs at the smallest multiple of rate_hz above this
  std::uint64_t seed = 1;
  std::string name;                     ///< dataset name; derived when empty
  std::string generator;                ///< provenance, e.g. the command line
};

/// Runs the simulation. Throws InputError for bad options.
Dataset Simulate(const SimulationConfig& config);

/// The tire truth parameters of one axle for a configuration.
TireParams AxleTireParams(const SimulationConfig& config, bool front);

}  // namespace mubench
