#pragma once
// Closed-loop driver: pure-pursuit path following with a steering actuator of
// limited angle, rate and bandwidth, and a PI speed controller with feed-forward
// that commands drive torque (split front/rear by ChassisParams::drive_share_front)
// or four-wheel brake torque, both
// through a wheel-slip limiter (the car's traction control and ABS).
// Open-loop steering (sine steer, step steer) replaces the path follower.
// The slip limiter's slip is against the body's vx, or (slip_control_per_wheel)
// against each wheel's own longitudinal speed.
#include <functional>
#include <memory>

#include "datasets/path.h"
#include "datasets/vehicle_model.h"

namespace mubench {

struct DriverOptions {
  double update_rate_hz = 100.0;        ///< the driver's decisions, held in between
  double preview_time_s = 0.6;          ///< look-ahead distance = max(min, vx * preview)
  double min_lookahead_m = 6.0;
  double steer_max_rad = 0.55;          ///< road-wheel angle limit (about 500 deg at the steering wheel)
  double steer_rate_max_rad_s = 0.9;    ///< road-wheel rate limit (about 800 deg/s at the steering wheel)
  double steer_lag_s = 0.05;            ///< first-order actuator/arm lag
  double countersteer_gain_s = 1.0;     ///< rad of steer per rad/s of yaw rate beyond the path's
  double speed_kp_per_s = 0.8;          ///< m/s^2 per m/s of speed error
  double speed_ki_per_s2 = 0.2;
  double max_accel_mps2 = 3.0;
  double max_decel_mps2 = 6.0;
  double slip_control_threshold = 0.08;  ///< TCS/ABS: |slip| where torque starts to be cut
  double slip_control_band = 0.05;       ///< slip beyond the threshold at which the torque is fully cut
  /// The slip limiter's slip: false (the default, and every scenario before the
  /// longitudinal manoeuvres) against the body's vx; true against each wheel's
  /// own longitudinal speed (the vehicle model's kappa, as an ABS whose
  /// reference speed is corrected for yaw rate and steering).
  bool slip_control_per_wheel = false;
};

class Driver {
 public:
  Driver(const DriverOptions& opt, const VehicleParams& vehicle, const ChassisParams& chassis,
         std::shared_ptr<const Path> path, std::function<double(double)> speed_ref_mps,
         std::function<double(double)> open_loop_steer_rad);

  /// Controls for the internal step starting at time t (s) of length dt (s).
  Controls Update(const VehicleState& s, double t, double dt);
  /// A pedal instead of the speed controller: the demanded acceleration
  /// (m/s^2, of time and speed), on top of the feed-forward of drag and rolling
  /// resistance (so a demand of 0 holds the speed), within the limits.
  void SetAccelerationDemand(std::function<double(double t, double vx)> demand) { demand_ = std::move(demand); }

 private:
  double PathSteer(const VehicleState& s);

  DriverOptions o_;
  VehicleParams v_;
  ChassisParams c_;
  std::shared_ptr<const Path> path_;
  std::function<double(double)> speed_ref_;
  std::function<double(double)> open_loop_;
  std::function<double(double, double)> demand_;
  double next_decision_t_ = 0.0;
  double steer_cmd_ = 0.0, steer_ = 0.0;
  double force_cmd_n_ = 0.0;
  double integral_ = 0.0;
  double s_near_ = 0.0;
};

}  // namespace mubench
