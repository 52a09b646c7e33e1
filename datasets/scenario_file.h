#pragma once
// Scenario files (YAML): a built-in scenario with its parameters, the roads,
// and overrides of the vehicle, chassis, tire truth, driver and sensors.
// Every key is checked; an unknown key or a bad value is an InputError naming
// the file, line and column. docs/simulator.md lists the keys.
#include <string>

#include "datasets/simulator.h"

namespace mubench {

SimulationConfig LoadSimulationFile(const std::string& path);

}  // namespace mubench
