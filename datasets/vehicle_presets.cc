#include "datasets/vehicle_presets.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

VehiclePreset Compact() {
  // A B/C-segment hatchback, 185/60 R15 tires: light, short, 62 % of the
  // weight on the front axle, front-wheel drive.
  VehiclePreset p{"compact_fwd", "compact front-wheel-drive hatchback: 1150 kg, wheelbase 2.50 m, 62 % front, h 0.52 m", {}, {}};
  VehicleParams& v = p.vehicle;
  v.mass_kg = 1150.0;
  v.yaw_inertia_kgm2 = 1650.0;
  v.roll_inertia_kgm2 = 400.0;
  v.cg_to_front_axle_m = 0.95;
  v.cg_to_rear_axle_m = 1.55;
  v.track_front_m = 1.46;
  v.track_rear_m = 1.44;
  v.cg_height_m = 0.52;
  v.roll_axis_height_m = 0.08;
  v.roll_stiffness_front_nm_per_rad = 42000.0;
  v.roll_stiffness_rear_nm_per_rad = 28000.0;
  v.roll_damping_nms_per_rad = 4000.0;
  v.wheel_radius_m = 0.29;
  v.cornering_stiffness_front_n_per_rad = 48000.0;  // 3.5 kN static load per front tire
  v.cornering_stiffness_rear_n_per_rad = 38000.0;   // 2.1 kN per rear tire
  v.steering_ratio = 15.0;       // a quick rack of a small car
  v.mechanical_trail_m = 0.018;
  ChassisParams& c = p.chassis;
  c.wheel_inertia_kgm2 = 0.8;
  c.drag_area_m2 = 0.64;
  c.brake_share_front = 0.70;
  c.drive_share_front = 1.0;
  return p;
}

VehiclePreset MidsizeRwd() {
  // A D-segment saloon, 225/50 R17 tires, 52/48 weight split, rear-wheel drive.
  VehiclePreset p{"midsize_rwd", "mid-size rear-wheel-drive saloon: 1600 kg, wheelbase 2.85 m, 52 % front, h 0.53 m", {}, {}};
  VehicleParams& v = p.vehicle;
  v.mass_kg = 1600.0;
  v.yaw_inertia_kgm2 = 2900.0;
  v.roll_inertia_kgm2 = 600.0;
  v.cg_to_front_axle_m = 1.37;
  v.cg_to_rear_axle_m = 1.48;
  v.track_front_m = 1.56;
  v.track_rear_m = 1.58;
  v.cg_height_m = 0.53;
  v.roll_axis_height_m = 0.10;
  v.roll_stiffness_front_nm_per_rad = 60000.0;
  v.roll_stiffness_rear_nm_per_rad = 45000.0;
  v.roll_damping_nms_per_rad = 5500.0;
  v.wheel_radius_m = 0.32;
  v.cornering_stiffness_front_n_per_rad = 65000.0;  // 4.1 kN per front tire
  v.cornering_stiffness_rear_n_per_rad = 72000.0;   // 3.8 kN per rear tire (wider)
  v.steering_ratio = 15.5;
  v.mechanical_trail_m = 0.025;  // rear-wheel drive: more caster
  ChassisParams& c = p.chassis;
  c.wheel_inertia_kgm2 = 1.1;
  c.drag_area_m2 = 0.62;
  c.brake_share_front = 0.62;
  c.drive_share_front = 0.0;
  return p;
}

VehiclePreset Suv() {
  // A large SUV, 255/55 R19 tires: heavy, high centre of gravity, long
  // wheelbase, full-time all-wheel drive split 40/60.
  VehiclePreset p{"suv", "large all-wheel-drive SUV: 2200 kg, wheelbase 2.90 m, 53 % front, h 0.72 m, drive 40/60", {}, {}};
  VehicleParams& v = p.vehicle;
  v.mass_kg = 2200.0;
  v.yaw_inertia_kgm2 = 4200.0;
  v.roll_inertia_kgm2 = 900.0;
  v.cg_to_front_axle_m = 1.36;
  v.cg_to_rear_axle_m = 1.54;
  v.track_front_m = 1.64;
  v.track_rear_m = 1.65;
  v.cg_height_m = 0.72;
  v.roll_axis_height_m = 0.15;
  v.roll_stiffness_front_nm_per_rad = 95000.0;
  v.roll_stiffness_rear_nm_per_rad = 70000.0;
  v.roll_damping_nms_per_rad = 8000.0;
  v.wheel_radius_m = 0.36;
  v.cornering_stiffness_front_n_per_rad = 80000.0;  // 5.7 kN per front tire
  v.cornering_stiffness_rear_n_per_rad = 82000.0;   // 5.1 kN per rear tire
  v.steering_ratio = 17.0;       // a slower rack for a heavy car
  v.mechanical_trail_m = 0.03;
  ChassisParams& c = p.chassis;
  c.wheel_inertia_kgm2 = 1.6;
  c.drag_area_m2 = 0.95;
  c.brake_share_front = 0.68;
  c.drive_share_front = 0.4;
  return p;
}

}  // namespace

const std::vector<VehiclePreset>& VehiclePresets() {
  static const std::vector<VehiclePreset> presets = {
      {"midsize", "the default: the spec's mid-size front-wheel-drive hatchback, 1500 kg, wheelbase 2.60 m, 58 % front, h 0.55 m", {}, {}},
      Compact(),
      MidsizeRwd(),
      Suv(),
  };
  return presets;
}

const VehiclePreset* FindVehiclePreset(const std::string& name) {
  for (const auto& p : VehiclePresets())
    if (p.name == name) return &p;
  return nullptr;
}

const VehiclePreset& GetVehiclePreset(const std::string& name, const std::string& where) {
  if (const VehiclePreset* p = FindVehiclePreset(name)) return *p;
  std::string valid;
  for (const auto& p : VehiclePresets()) valid += (valid.empty() ? "" : ", ") + p.name;
  throw InputError(fmt::format("{}: unknown vehicle '{}'; valid: {}", where, name, valid));
}

}  // namespace mubench
