#pragma once
// Scenario files (YAML): a built-in scenario with its parameters, the roads,
// and overrides of the vehicle, chassis, tire truth, driver and sensors.
// Every key is checked; an unknown key or a bad value is an InputError naming
// the file, line and column. docs/simulator.md lists the keys.
#include <string>
#include <vector>

#include "datasets/simulator.h"

namespace YAML {
class Node;
}

namespace mubench {

/// A road layout at given distances, from a `stretches:` list.
struct RoadLayout {
  std::vector<RoadState> roads;
  std::vector<double> start_m;   ///< where each road begins (m); the first 0
  std::vector<double> mu_right;  ///< empty, or one per road (the stretch's mu_right, else its mu)
};

/// Reads `stretches: [{road: dry}, {at_m: 150, road: ice, mu_right: 0.9}, ...]`:
/// the first stretch without `at_m` (or at 0), every later one with an `at_m`
/// beyond the one before; `road` a named road or a friction in (0, 2];
/// `mu_right` optional, in (0, 2]. Errors are InputErrors naming
/// `path:line:column` and the key. Shared by scenario files and suites.
RoadLayout ParseStretches(const YAML::Node& node, const std::string& path);

/// `vehicle_preset`, when not empty, replaces the file's `vehicle_preset` key
/// (the command line's --vehicle); the file's `vehicle:` and `chassis:` keys
/// still refine it.
SimulationConfig LoadSimulationFile(const std::string& path, const std::string& vehicle_preset = "");

}  // namespace mubench
