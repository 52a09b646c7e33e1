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
#include "datasets/steering.h"
#include "datasets/vehicle_model.h"

namespace mubench {

enum class RoadMode {
  kSingle,      ///< one road
  kConcat,      ///< one run per road, joined in time (the seed's protocol)
  kContinuous,  ///< one drive whose road changes under the car at equal distances
};

/// What the dataset's vehicle description gets wrong about the simulated car
/// (a real car never matches its data sheet). Relative changes of the written
/// values; the simulation itself uses the true vehicle.
struct VehicleMismatch {
  double mass = 0.0;                 ///< written mass = true x (1 + mass)
  double cornering_stiffness = 0.0;  ///< both axles' nominal stiffness x (1 + value)
  double cg_position = 0.0;          ///< cg_to_front_axle_m x (1 + value), wheelbase kept
  bool any() const { return mass != 0.0 || cornering_stiffness != 0.0 || cg_position != 0.0; }
  /// Sets one key (mass, cornering_stiffness, cg_position); InputError names `where`.
  void Set(const std::string& key, double value, const std::string& where);
  static const std::vector<std::string>& Keys();
};

struct SimulationConfig {
  std::string scenario = "chicane";
  std::map<std::string, double> scenario_params;  ///< overrides of the scenario's defaults
  /// With kConcat: per-road overrides on top of scenario_params (empty, or one
  /// map per road), e.g. each run at its own speed, as in a log stitched from runs.
  std::vector<std::map<std::string, double>> road_params;
  std::vector<RoadState> roads = {{"dry", 0.9}};
  /// Optional mu-split: friction under the right-hand wheels per road (same length as roads).
  std::vector<double> mu_right;
  RoadMode mode = RoadMode::kSingle;
  /// With kContinuous: where each road begins (m along the drive, the cg's
  /// odometer), one per road, the first at 0, strictly increasing (scenario
  /// files: `stretches`). Empty: equal distances, one run of the scenario per road.
  std::vector<double> road_start_m;
  /// With road_start_m: the length of the drive (m). The scenario is repeated
  /// as often as it takes and the drive ends when the cg has covered this
  /// distance. 0: the last road's start plus one run of the scenario.
  double distance_m = 0.0;
  VehicleParams vehicle;
  ChassisParams chassis;
  std::string tire_model = "magic_formula";  ///< the family (TireModelNames)
  std::string tire_preset;   ///< the preset that set tire_model and tire, for the provenance; empty: none
  std::string vehicle_preset;  ///< the preset that set vehicle and chassis, for the provenance; empty: none
  TireParams tire;  ///< shape and load sensitivity; C_alpha and Fz0 come from the vehicle
  /// Load sensitivity of the stiffness: when unset, the Magic Formula and
  /// TMeasy are load dependent and Dugoff and brush are not (so an estimator
  /// assuming them can be exact).
  std::optional<double> load_sensitivity_p;
  DriverOptions driver;
  SensorOptions sensors;
  SteeringSystem steering;  ///< the power steering behind `steer_torque` (datasets/steering.h)
  bool noise = true;
  std::string noise_profile = "default";  ///< name of `sensors` (default, realistic), for the provenance
  VehicleMismatch vehicle_mismatch;
  double rate_hz = 426.0;               ///< output sample rate
  double min_internal_rate_hz = 1000.0; ///< integration runs at the smallest multiple of rate_hz above this
  std::uint64_t seed = 1;
  std::string name;                     ///< dataset name; derived when empty
  std::string generator;                ///< provenance, e.g. the command line
};

/// Limits of what a simulation may ask for (docs/simulator.md): the output
/// rate, the integration rate, and (with the scenarios' 24 h) the samples.
inline constexpr double kMaxRateHz = 10000.0, kMaxInternalRateHz = 100000.0;
/// Integrator steps per output sample at most (an output rate of 0.01 Hz at 1 kHz).
inline constexpr double kMaxSubsteps = 100000.0;
/// Samples a simulation may write: about 0.9 GB in memory at 593 bytes a
/// sample (docs/simulator.md, "Limits"); at least kMinSamples.
inline constexpr double kMaxSamples = static_cast<double>(kMaxDatasetRows), kMinSamples = 2;

/// Runs the simulation. Throws InputError for bad options.
/// Every check Simulate makes before it runs (rates, roads, vehicle,
/// steering, the scenario's parameters, the written vehicle of a
/// vehicle_mismatch, the samples asked for), without simulating: a suite runs
/// it on every dataset before its first job.
void CheckSimulation(const SimulationConfig& cfg);

Dataset Simulate(const SimulationConfig& config);

/// The tire truth parameters of one axle for a configuration.
TireParams AxleTireParams(const SimulationConfig& config, bool front);

/// Chooses the tire truth by preset or family name (core/tire_presets.h): a
/// family name changes the family only, a preset its family and shape values.
/// InputError naming `where` and the valid names for an unknown name.
void SelectTire(SimulationConfig& config, const std::string& name, const std::string& where);
/// Replaces vehicle and chassis by a named vehicle (datasets/vehicle_presets.h).
void SelectVehicle(SimulationConfig& config, const std::string& name, const std::string& where);

}  // namespace mubench
