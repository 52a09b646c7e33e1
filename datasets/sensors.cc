#include "datasets/sensors.h"

namespace mubench {

SensorOptions SensorOptions::None() {
  SensorOptions o;
  for (const auto& n : Names()) *o.Find(n) = SensorNoise{0.0, 0.0};
  return o;
}

const std::vector<std::string>& SensorOptions::Names() {
  static const std::vector<std::string> names = {"ax", "ay", "yaw_rate", "steer", "vx", "omega",
                                                 "roll_rate", "defl", "fy", "fz", "alpha"};
  return names;
}

SensorNoise* SensorOptions::Find(const std::string& name) {
  SensorNoise* table[] = {&ax, &ay, &yaw_rate, &steer, &vx, &omega, &roll_rate, &defl, &fy, &fz, &alpha};
  const auto& names = Names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return table[i];
  return nullptr;
}

}  // namespace mubench
