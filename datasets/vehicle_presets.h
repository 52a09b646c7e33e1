#pragma once
// Named vehicles for the simulator: the dataset's vehicle keys (VehicleParams)
// and the simulator-only chassis values (ChassisParams: wheel inertia, drag,
// brake and drive split). `midsize` is the default, VehicleParams{} and
// ChassisParams{} exactly.
#include <string>
#include <vector>

#include "core/vehicle_params.h"
#include "datasets/vehicle_model.h"

namespace mubench {

struct VehiclePreset {
  std::string name;
  std::string description;  ///< one line
  VehicleParams vehicle;
  ChassisParams chassis;
};

/// The built-in vehicles, the default first.
const std::vector<VehiclePreset>& VehiclePresets();
/// A preset by name, or nullptr.
const VehiclePreset* FindVehiclePreset(const std::string& name);
/// The preset by name; InputError naming `where` and the valid names otherwise.
const VehiclePreset& GetVehiclePreset(const std::string& name, const std::string& where);

}  // namespace mubench
