#pragma once
// Driving scenarios: a reference path (or an open-loop steering input), a speed
// reference and a duration. Each built-in scenario has named numeric
// parameters with defaults that a scenario file or `--set` can change.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "datasets/path.h"

namespace mubench {

struct ScenarioParam {
  std::string key;
  double value;
  std::string help;  ///< meaning and unit
};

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
};

const std::vector<ScenarioInfo>& BuiltinScenarios();
const ScenarioInfo* FindScenario(const std::string& name);

/// Builds a scenario. `overrides` must name parameters of the scenario (else
/// InputError listing the valid ones). `repeats` > 1 drives the scenario that
/// many times in a row in one run (periodic path, steering and speed), for
/// drives over changing roads.
Scenario BuildScenario(const std::string& name, const std::map<std::string, double>& overrides, int repeats = 1);

}  // namespace mubench
