#pragma once
// Vehicle parameters as the dataset's "vehicle" object carries them
// (dataset-format.md). Defaults are the spec's example, a mid-size hatchback.
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace mubench {

struct VehicleParams {
  double mass_kg = 1500.0;
  double yaw_inertia_kgm2 = 2500.0;
  double roll_inertia_kgm2 = 550.0;               ///< about the roll axis
  double cg_to_front_axle_m = 1.10;               ///< a
  double cg_to_rear_axle_m = 1.50;                ///< b
  double track_front_m = 1.50;
  double track_rear_m = 1.50;
  double cg_height_m = 0.55;
  double roll_axis_height_m = 0.10;               ///< roll axis height under the cg
  double roll_stiffness_front_nm_per_rad = 55000.0;
  double roll_stiffness_rear_nm_per_rad = 40000.0;
  double roll_damping_nms_per_rad = 5000.0;       ///< both axles together
  double wheel_radius_m = 0.31;
  double cornering_stiffness_front_n_per_rad = 60000.0;  ///< per tire, nominal load
  double cornering_stiffness_rear_n_per_rad = 55000.0;   ///< per tire, nominal load
  /// Steering-wheel angle over road-wheel angle (1); relates `steer_torque` to
  /// the moments about the front wheels' steering axes.
  double steering_ratio = 16.0;
  /// Caster (mechanical) trail (m): the steering axis meets the ground this far
  /// ahead of the contact centre, so Fy acts on it with the arm pneumatic + mechanical trail.
  double mechanical_trail_m = 0.02;
  /// Electric power steering assist gain A (1): the assist motor adds A times
  /// the driver's torque, so the column sensor sees 1 / (1 + A) of the
  /// steering-axis moment over the ratio (datasets/steering.h). 0: manual steering.
  double steering_assist_gain = 2.0;

  /// Optional keys that a dataset did not give; their defaults above are in use.
  std::set<std::string> defaulted_keys;

  double wheelbase_m() const { return cg_to_front_axle_m + cg_to_rear_axle_m; }
  double track_m(int wheel) const;
  /// Static vertical load of one tire of the axle of `wheel` (N).
  double static_load_n(int wheel, double g = 9.81) const;
  double cornering_stiffness_n_per_rad(int wheel) const;
  /// Longitudinal position of the wheel from the cg (m, forward positive).
  double wheel_x_m(int wheel) const;
  /// Lateral position of the wheel from the cg (m, left positive).
  double wheel_y_m(int wheel) const;

  /// Checks physical sense; on failure fills `error` with the offending key.
  bool IsValid(std::string* error) const;
};

/// Reads the "vehicle" object. `where` names the file for errors. Required keys
/// missing, or values not positive numbers, raise InputError naming the key.
VehicleParams VehicleFromJson(const nlohmann::ordered_json& j, const std::string& where);
/// Writes every key that is not in defaulted_keys, in the spec's order.
nlohmann::ordered_json VehicleToJson(const VehicleParams& v);
/// Applies overrides (e.g. from a scenario file); unknown keys raise InputError.
void ApplyVehicleOverride(VehicleParams& v, const std::string& key, double value, const std::string& where);

extern const double kGravity;  ///< m/s^2

}  // namespace mubench
