#include "datasets/sensors.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

SensorOptions SensorOptions::None() {
  SensorOptions o;
  for (const auto& n : Names()) *o.Find(n) = SensorNoise{0.0, 0.0, 0.0, 300.0};
  return o;
}

SensorOptions SensorOptions::Realistic() {
  SensorOptions o;
  o.ax = {0.05, 0.08, 0.05, 300.0};          // m/s^2: 0.5 deg of pitch tilt, drift with temperature
  o.ay = {0.05, -0.10, 0.06, 240.0};         // m/s^2: 0.6 deg of roll tilt or road camber
  o.yaw_rate = {0.003, 0.004, 0.003, 200.0}; // rad/s: 0.23 deg/s offset, 0.17 deg/s drift
  o.roll_rate = {0.003, 0.004, 0.003, 200.0};
  o.steer = {0.0002, 0.0015, 0.0, 300.0};    // rad road-wheel: 0.09 deg (1.4 deg at the steering wheel)
  o.steer_torque = {0.05, 0.1, 0.05, 300.0}; // N m: torsion-bar offset and its temperature drift
  return o;
}

SensorOptions SensorOptions::Profile(const std::string& name, const std::string& where) {
  if (name == "default") return SensorOptions{};
  if (name == "realistic") return Realistic();
  if (name == "none") return None();
  throw InputError(fmt::format("{}: unknown noise profile '{}'; valid: default, realistic, none", where, name));
}

const std::vector<std::string>& SensorOptions::Names() {
  static const std::vector<std::string> names = {"ax", "ay", "yaw_rate", "steer", "vx", "omega",
                                                 "roll_rate", "defl", "fy", "fz", "alpha",
                                                 "fx", "mz", "kappa", "steer_torque"};
  return names;
}

SensorNoise* SensorOptions::Find(const std::string& name) {
  SensorNoise* table[] = {&ax, &ay, &yaw_rate, &steer, &vx, &omega, &roll_rate, &defl, &fy, &fz, &alpha, &fx, &mz, &kappa, &steer_torque};
  const auto& names = Names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return table[i];
  return nullptr;
}

}  // namespace mubench
