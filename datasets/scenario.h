#pragma once
// Driving scenarios: a reference path (or an open-loop steering input), a speed
// reference and a duration. Each built-in scenario has named numeric
// parameters with defaults that a scenario file or `--set` can change.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "datasets/path.h"

namespace mubench {

struct ScenarioParam {
  std::string key;
  double value;
  std::string help;  ///< meaning and unit
};

/// The largest magnitude a scenario parameter may take, by its unit's suffix
/// (_kmh 500, _mps2 50, _g 5, _rad 1.5, _hz 100, _s 86400, _m 1e5; abs_slip
/// 1; counts and scales 1e4): BuildScenario refuses larger ones.
double ParamLimit(std::string_view key);

struct ScenarioInfo {
  std::string name;
  std::string description;
  std::vector<ScenarioParam> params;  ///< with their defaults
};

struct Scenario {
  std::string name;
  double duration_s = 10.0;
  double initial_speed_mps = 16.7;
  double run_length_m = 0.0;  ///< distance one run covers at the reference speed
  std::function<double(double)> speed_ref_mps;      ///< of time (s)
  std::shared_ptr<const Path> path;                  ///< null when steering is open loop
  std::function<double(double)> open_loop_steer_rad; ///< of time (s); empty when closed loop
  /// The manoeuvres with longitudinal excitation ask the driver for more than
  /// its everyday limits (DriverOptions::max_accel_mps2, max_decel_mps2): at
  /// least these (m/s^2); 0 keeps the driver's.
  double min_accel_limit_mps2 = 0.0;
  double min_decel_limit_mps2 = 0.0;
  /// |slip| the ABS and traction control hold (the driver's slip limiter is
  /// centred on it); 0 keeps DriverOptions::slip_control_threshold.
  double slip_target = 0.0;
  /// The slip limiter against each wheel's own speed (DriverOptions::slip_control_per_wheel).
  bool wheel_slip_control = false;
  /// A pedal instead of the speed controller (Driver::SetAccelerationDemand):
  /// the demanded acceleration (m/s^2) of time (s) and speed (m/s); empty: the
  /// driver follows speed_ref_mps.
  std::function<double(double, double)> accel_demand_mps2;
};

const std::vector<ScenarioInfo>& BuiltinScenarios();
const ScenarioInfo* FindScenario(const std::string& name);

/// Builds a scenario. `overrides` must name parameters of the scenario (else
/// InputError listing the valid ones). `repeats` > 1 drives the scenario that
/// many times in a row in one run (periodic path, steering and speed), for
/// drives over changing roads.
Scenario BuildScenario(const std::string& name, const std::map<std::string, double>& overrides, int repeats = 1);

}  // namespace mubench
