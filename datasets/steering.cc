#include "datasets/steering.h"

#include <cmath>

#include <fmt/format.h>

namespace mubench {

bool SteeringSystem::IsValid(std::string* error) const {
  auto fail = [&](const char* key, double v, const char* want) {
    if (error) *error = fmt::format("steering.{}: expected {}, found {}", key, want, v);
    return false;
  };
  if (!(assist_gain >= 0.0 && assist_gain < 1000.0)) return fail("assist_gain", assist_gain, "a number in [0, 1000)");
  if (!(friction_nm >= 0.0 && friction_nm < 100.0)) return fail("friction_nm", friction_nm, "a number in [0, 100) N m");
  if (!(friction_rate_rad_s > 0.0 && std::isfinite(friction_rate_rad_s)))
    return fail("friction_rate_rad_s", friction_rate_rad_s, "a positive number");
  return true;
}

double SteerColumnTorque(const SteeringSystem& s, double steering_ratio, double mechanical_trail_m, double mz_fl, double mz_fr,
                         double fy_fl, double fy_fr, double steer_rate_rad_s) {
  const double m_axis = (mz_fl - mechanical_trail_m * fy_fl) + (mz_fr - mechanical_trail_m * fy_fr);
  const double friction = s.friction_nm * std::tanh(steering_ratio * steer_rate_rad_s / s.friction_rate_rad_s);
  return (-m_axis / steering_ratio + friction) / (1.0 + s.assist_gain);
}

}  // namespace mubench
