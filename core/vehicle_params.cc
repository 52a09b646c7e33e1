#include "core/vehicle_params.h"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/wheels.h"

namespace mubench {

const double kGravity = 9.81;

namespace {

struct KeyInfo {
  const char* key;
  double VehicleParams::*member;
  bool required;
  bool allow_zero;
};

// The spec's key order; required keys as dataset-format.md lists them.
constexpr std::array<KeyInfo, 18> kKeys = {{
    {"mass_kg", &VehicleParams::mass_kg, true, false},
    {"yaw_inertia_kgm2", &VehicleParams::yaw_inertia_kgm2, false, false},
    {"roll_inertia_kgm2", &VehicleParams::roll_inertia_kgm2, false, false},
    {"cg_to_front_axle_m", &VehicleParams::cg_to_front_axle_m, true, false},
    {"cg_to_rear_axle_m", &VehicleParams::cg_to_rear_axle_m, true, false},
    {"track_front_m", &VehicleParams::track_front_m, true, false},
    {"track_rear_m", &VehicleParams::track_rear_m, true, false},
    {"cg_height_m", &VehicleParams::cg_height_m, true, false},
    {"roll_axis_height_m", &VehicleParams::roll_axis_height_m, false, true},
    {"roll_stiffness_front_nm_per_rad", &VehicleParams::roll_stiffness_front_nm_per_rad, false, false},
    {"roll_stiffness_rear_nm_per_rad", &VehicleParams::roll_stiffness_rear_nm_per_rad, false, false},
    {"roll_damping_nms_per_rad", &VehicleParams::roll_damping_nms_per_rad, false, true},
    {"wheel_radius_m", &VehicleParams::wheel_radius_m, false, false},
    {"cornering_stiffness_front_n_per_rad", &VehicleParams::cornering_stiffness_front_n_per_rad, true, false},
    {"cornering_stiffness_rear_n_per_rad", &VehicleParams::cornering_stiffness_rear_n_per_rad, true, false},
    {"steering_ratio", &VehicleParams::steering_ratio, false, false},
    {"mechanical_trail_m", &VehicleParams::mechanical_trail_m, false, true},
    {"steering_assist_gain", &VehicleParams::steering_assist_gain, false, true},
}};

const KeyInfo* FindKey(const std::string& key) {
  for (const auto& k : kKeys)
    if (key == k.key) return &k;
  return nullptr;
}

std::string KnownKeys() {
  std::string out;
  for (const auto& k : kKeys) out += (out.empty() ? "" : ", ") + std::string(k.key);
  return out;
}

}  // namespace

double VehicleParams::track_m(int wheel) const { return IsFront(wheel) ? track_front_m : track_rear_m; }

double VehicleParams::static_load_n(int wheel, double g) const {
  const double axle_share = IsFront(wheel) ? cg_to_rear_axle_m / wheelbase_m() : cg_to_front_axle_m / wheelbase_m();
  return 0.5 * mass_kg * g * axle_share;
}

double VehicleParams::cornering_stiffness_n_per_rad(int wheel) const {
  return IsFront(wheel) ? cornering_stiffness_front_n_per_rad : cornering_stiffness_rear_n_per_rad;
}

double VehicleParams::wheel_x_m(int wheel) const { return IsFront(wheel) ? cg_to_front_axle_m : -cg_to_rear_axle_m; }

double VehicleParams::wheel_y_m(int wheel) const { return (IsLeft(wheel) ? 0.5 : -0.5) * track_m(wheel); }

bool VehicleParams::IsValid(std::string* error) const {
  for (const auto& k : kKeys) {
    const double v = this->*(k.member);
    if (!std::isfinite(v) || v < 0.0 || (!k.allow_zero && v == 0.0)) {
      if (error) *error = fmt::format("key 'vehicle.{}': expected a {} number, found {}", k.key, k.allow_zero ? "non-negative" : "positive", v);
      return false;
    }
  }
  if (roll_axis_height_m >= cg_height_m) {
    if (error) *error = fmt::format("key 'vehicle.roll_axis_height_m': must be below cg_height_m ({}), found {}", cg_height_m, roll_axis_height_m);
    return false;
  }
  return true;
}

VehicleParams VehicleFromJson(const nlohmann::ordered_json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(fmt::format("{}: key 'vehicle': expected an object", where));
  VehicleParams v;
  for (const auto& k : kKeys) {
    auto it = j.find(k.key);
    if (it == j.end()) {
      if (k.required) throw InputError(fmt::format("{}: key 'vehicle.{}': required key is missing", where, k.key));
      v.defaulted_keys.insert(k.key);
      continue;
    }
    if (!it->is_number())
      throw InputError(fmt::format("{}: key 'vehicle.{}': expected a number, found {}", where, k.key, it->dump()));
    v.*(k.member) = it->get<double>();
  }
  std::string err;
  if (!v.IsValid(&err)) throw InputError(fmt::format("{}: {}", where, err));
  return v;
}

nlohmann::ordered_json VehicleToJson(const VehicleParams& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& k : kKeys)
    if (!v.defaulted_keys.count(k.key)) j[k.key] = v.*(k.member);
  return j;
}

void ApplyVehicleOverride(VehicleParams& v, const std::string& key, double value, const std::string& where) {
  const KeyInfo* k = FindKey(key);
  if (!k) throw InputError(fmt::format("{}: unknown vehicle key '{}'; valid keys: {}", where, key, KnownKeys()));
  v.*(k->member) = value;
  v.defaulted_keys.erase(key);
  std::string err;
  if (!v.IsValid(&err)) throw InputError(fmt::format("{}: {}", where, err));
}

}  // namespace mubench
