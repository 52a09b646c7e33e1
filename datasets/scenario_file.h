#pragma once
// Scenario files (YAML): a built-in scenario with its parameters, the roads,
// and overrides of the vehicle, chassis, tire truth, driver and sensors.
// Every key is checked; an unknown key or a bad value is an InputError naming
// the file, line and column. docs/simulator.md lists the keys.
#include <string>

#include "datasets/simulator.h"

namespace mubench {

/// `vehicle_preset`, when not empty, replaces the file's `vehicle_preset` key
/// (the command line's --vehicle); the file's `vehicle:` and `chassis:` keys
/// still refine it.
SimulationConfig LoadSimulationFile(const std::string& path, const std::string& vehicle_preset = "");

}  // namespace mubench
