#include "core/sensor_sample.h"

#include <cmath>
#include <string>

namespace mubench {

std::vector<SensorSample> SensorSamples(const Dataset& ds, bool production_only, SensorSet* present) {
  const std::size_t n = ds.rows();
  std::vector<SensorSample> out(n);
  auto fill = [&](const char* name, auto member) {
    if (const auto* c = ds.Find(name))
      for (std::size_t i = 0; i < n; ++i) out[i].*member = (*c)[i];
    return ds.Has(name);
  };
  auto fill4 = [&](const char* prefix, auto member) {
    bool all = true;
    for (int w = 0; w < kNumWheels; ++w) {
      const auto* c = ds.Find(std::string(prefix) + std::string(kWheelNames[w]));
      all = all && c;
      if (c)
        for (std::size_t i = 0; i < n; ++i) (out[i].*member)[w] = (*c)[i];
    }
    return all;
  };
  fill("t", &SensorSample::t);
  fill("ax", &SensorSample::ax);
  fill("ay", &SensorSample::ay);
  fill("yaw_rate", &SensorSample::yaw_rate);
  fill("steer", &SensorSample::steer);
  SensorSet set;
  set.vx = fill("vx", &SensorSample::vx);
  const bool omega = fill4("omega_", &SensorSample::omega);
  if (!production_only) {
    set.roll_rate = fill("roll_rate", &SensorSample::roll_rate);
    set.deflections = fill4("defl_", &SensorSample::defl);
  }
  fill4("fy_", &SensorSample::fy);
  fill4("fz_", &SensorSample::fz);
  fill4("alpha_", &SensorSample::alpha);
  fill4("true_fy_", &SensorSample::true_fy);
  fill4("true_fz_", &SensorSample::true_fz);
  fill4("true_alpha_", &SensorSample::true_alpha);
  fill4("fx_", &SensorSample::fx);
  fill4("true_fx_", &SensorSample::true_fx);
  fill4("mz_", &SensorSample::mz);
  fill4("true_mz_", &SensorSample::true_mz);
  fill4("kappa_", &SensorSample::kappa);
  fill4("true_kappa_", &SensorSample::true_kappa);
  fill("steer_torque", &SensorSample::steer_torque);
  if (!set.vx && omega) {
    const double r = ds.meta.vehicle.wheel_radius_m;
    for (auto& s : out) s.vx = 0.25 * r * (s.omega[0] + s.omega[1] + s.omega[2] + s.omega[3]);
  }
  if (present) *present = set;
  return out;
}

}  // namespace mubench
