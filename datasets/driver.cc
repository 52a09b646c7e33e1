#include "datasets/driver.h"

#include <algorithm>
#include <cmath>

namespace mubench {

Driver::Driver(const DriverOptions& opt, const VehicleParams& vehicle, const ChassisParams& chassis,
               std::shared_ptr<const Path> path, std::function<double(double)> speed_ref_mps,
               std::function<double(double)> open_loop_steer_rad)
    : o_(opt), v_(vehicle), c_(chassis), path_(std::move(path)), speed_ref_(std::move(speed_ref_mps)),
      open_loop_(std::move(open_loop_steer_rad)) {}

double Driver::PathSteer(const VehicleState& s) {
  // Track the nearest path point by a local search forward from the last one.
  auto dist2 = [&](double q) {
    const Point2 p = path_->At(q);
    return (p.x - s.x_m) * (p.x - s.x_m) + (p.y - s.y_m) * (p.y - s.y_m);
  };
  // Coarse scan (0.5 m), then golden-section refinement around the best point.
  double best = s_near_, best_d = dist2(s_near_);
  for (double q = s_near_ - 2.0; q <= s_near_ + 8.0; q += 0.5) {
    const double d = dist2(q);
    if (d < best_d) best_d = d, best = q;
  }
  constexpr double kGolden = 0.6180339887498949;
  double lo = best - 0.5, hi = best + 0.5;
  for (int i = 0; i < 20; ++i) {
    const double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
    if (dist2(a) < dist2(b))
      hi = b;
    else
      lo = a;
  }
  s_near_ = 0.5 * (lo + hi);
  const double lookahead = std::max(o_.min_lookahead_m, std::abs(s.vx) * o_.preview_time_s);
  const Point2 target = path_->At(s_near_ + lookahead);
  // Target in the body frame; pure pursuit: delta = atan(2 L sin(eta) / l_d).
  const double dx = target.x - s.x_m, dy = target.y - s.y_m;
  const double cp = std::cos(s.psi_rad), sp = std::sin(s.psi_rad);
  const double bx = dx * cp + dy * sp, by = -dx * sp + dy * cp;
  const double ld = std::hypot(bx, by);
  const double eta = std::atan2(by, bx);
  const double curvature = 2.0 * std::sin(eta) / std::max(ld, 1e-3);
  double steer = std::atan(v_.wheelbase_m() * curvature);
  // Catching a slide: when the car yaws faster than the path asks (oversteer),
  // steer against the excess, as a skilled driver or a stability system does.
  const double r_wanted = s.vx * curvature;
  const double excess = s.r - r_wanted;
  if (excess * s.r > 0.0 && std::abs(s.r) > std::abs(r_wanted)) steer -= o_.countersteer_gain_s * excess;
  return steer;
}

Controls Driver::Update(const VehicleState& s, double t, double dt) {
  if (t + 1e-12 >= next_decision_t_) {
    next_decision_t_ += 1.0 / o_.update_rate_hz;
    steer_cmd_ = open_loop_ ? open_loop_(t) : PathSteer(s);
    steer_cmd_ = std::clamp(steer_cmd_, -o_.steer_max_rad, o_.steer_max_rad);
    // Speed: PI with feed-forward of drag, rolling resistance and the reference's slope.
    const double ddt = 1.0 / o_.update_rate_hz;
    const double vref = speed_ref_(t);
    const double dvref = (speed_ref_(t + ddt) - vref) / ddt;
    const double err = vref - s.vx;
    const double m = v_.mass_kg;
    const double ff = 0.5 * c_.air_density_kg_m3 * c_.drag_area_m2 * s.vx * std::abs(s.vx) +
                      c_.rolling_resistance * m * kGravity + m * dvref;
    double f = ff + m * (o_.speed_kp_per_s * err + o_.speed_ki_per_s2 * integral_);
    const double f_max = m * o_.max_accel_mps2, f_min = -m * o_.max_decel_mps2;
    if (demand_) {
      f = ff - m * dvref + m * demand_(t, s.vx);  // the pedal: the resistances' feed-forward plus the demand
    } else if ((f < f_max || err < 0) && (f > f_min || err > 0)) {
      integral_ += err * ddt;  // anti-windup
    }
    force_cmd_n_ = std::clamp(f, f_min, f_max);
  }
  // Steering actuator: first-order lag, rate limited.
  const double rate = std::clamp((steer_cmd_ - steer_) / o_.steer_lag_s, -o_.steer_rate_max_rad_s, o_.steer_rate_max_rad_s);
  steer_ = std::clamp(steer_ + rate * dt, -o_.steer_max_rad, o_.steer_max_rad);

  Controls u;
  u.steer_rad = steer_;
  u.steer_rate_rad_s = rate;
  const double torque = force_cmd_n_ * v_.wheel_radius_m;
  // Slip limiter: scales a wheel's torque down as |slip| passes the threshold.
  // The slip against the body's vx, or the wheel's own (the vehicle model's
  // kappa: against the longitudinal speed of its contact point, in the steered
  // wheel's frame).
  const double cd = std::cos(steer_), sd = std::sin(steer_);
  auto limit = [&](int w) {
    double v_long = s.vx;
    if (o_.slip_control_per_wheel) {
      const double vxw = s.vx - s.r * v_.wheel_y_m(w), vyw = s.vy + s.r * v_.wheel_x_m(w);
      v_long = IsFront(w) ? vxw * cd + vyw * sd : vxw;
    }
    const double v_ref = std::max(std::abs(v_long), c_.min_slip_speed_mps);
    const double slip = std::abs(s.omega[w] * v_.wheel_radius_m - v_long) / v_ref;
    return std::clamp(1.0 - (slip - o_.slip_control_threshold) / o_.slip_control_band, 0.0, 1.0);
  };
  if (torque >= 0) {
    // A fixed front/rear split (1: front-wheel drive), open differentials.
    const double front = c_.drive_share_front;
    if (front > 0.0) {
      u.drive_nm[kFL] = 0.5 * front * torque * limit(kFL);
      u.drive_nm[kFR] = 0.5 * front * torque * limit(kFR);
    }
    if (front < 1.0) {
      u.drive_nm[kRL] = 0.5 * (1.0 - front) * torque * limit(kRL);
      u.drive_nm[kRR] = 0.5 * (1.0 - front) * torque * limit(kRR);
    }
  } else {
    const double b = -torque;
    for (int w = 0; w < kNumWheels; ++w)
      u.brake_nm[w] = 0.5 * b * (IsFront(w) ? c_.brake_share_front : 1.0 - c_.brake_share_front) * limit(w);
  }
  return u;
}

}  // namespace mubench
