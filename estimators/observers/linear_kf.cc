#include "estimators/observers/linear_kf.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace mubench {

void LinearKfOptions::Bind(OptionBinder& b) {
  b.Add("q_vy", &q_vy, "process noise density of vy ((m/s^2)^2 s)");
  b.Add("q_r", &q_r, "process noise density of the yaw rate ((rad/s^2)^2 s)");
  b.Add("r_yaw", &r_yaw, "yaw-rate measurement variance ((rad/s)^2)");
  b.Add("r_ay", &r_ay, "lateral-acceleration measurement variance ((m/s^2)^2)");
  b.Add("r_vx", &r_vx, "variance of the speed input, reported as vx's ((m/s)^2)");
  b.Add("p0_vy", &p0_vy, "initial variance of vy ((m/s)^2)");
  b.Add("yaw_accel_tau_s", &yaw_accel_tau_s, "low-pass time constant of the yaw acceleration behind the axle forces (s)");
  b.Add("split_exponent", &split_exponent, "left/right split of an axle force by Fz^e (1: load ratio)");
}

bool LinearKfOptions::IsValid(std::string* error) const {
  for (double v : {q_vy, q_r, r_yaw, r_ay, r_vx, p0_vy})
    if (!(v > 0)) {
      if (error) *error = "noise variances must be positive";
      return false;
    }
  if (!(yaw_accel_tau_s >= 0) || !(split_exponent >= 0 && split_exponent <= 2)) {
    if (error) *error = fmt::format("yaw_accel_tau_s must be non-negative and split_exponent in [0, 2]; found {}, {}",
                                    yaw_accel_tau_s, split_exponent);
    return false;
  }
  return true;
}

void LinearKfObserver::Reset(const VehicleParams& vehicle) {
  v_ = vehicle;
  loads_.Reset(vehicle);
  x_.setZero();
  p_ = Eigen::Matrix2d::Zero();
  p_(0, 0) = o_.p0_vy;
  p_(1, 1) = std::max(o_.r_yaw, 1e-4);
  t_prev_ = kNaN;
  r_prev_ = r_dot_ = 0;
}

double LinearKfObserver::SlipAngle(int w, double vx, double steer) const {
  const double vxw = vx - x_(1) * v_.wheel_y_m(w);
  const double vyw = x_(0) + x_(1) * v_.wheel_x_m(w);
  const double d = IsFront(w) ? steer : 0.0;
  const double v_long = vxw * std::cos(d) + vyw * std::sin(d);
  const double v_lat = -vxw * std::sin(d) + vyw * std::cos(d);
  return std::atan(v_lat / std::max(v_long, 3.0));
}

TireStates LinearKfObserver::Update(const SensorSample& s) {
  TireStates out;
  const bool first = std::isnan(t_prev_);
  const double dt = first ? 0.0 : s.t - t_prev_;
  t_prev_ = s.t;
  const LoadEstimate le = loads_.Update(s, dt > 0 ? dt : 1.0 / 426.0);
  const double vx_meas = std::isfinite(s.vx) ? s.vx : 10.0;
  const double vx = std::max(vx_meas, 3.0);
  const double steer = std::isfinite(s.steer) ? s.steer : 0.0;
  const double m = v_.mass_kg, iz = v_.yaw_inertia_kgm2, a = v_.cg_to_front_axle_m, b = v_.cg_to_rear_axle_m;
  const double cf = 2 * v_.cornering_stiffness_front_n_per_rad, cr = 2 * v_.cornering_stiffness_rear_n_per_rad;
  if (first) {
    x_(1) = std::isfinite(s.yaw_rate) ? s.yaw_rate : 0.0;
    r_prev_ = x_(1);
  }
  Eigen::Matrix2d A;
  A << -(cf + cr) / (m * vx), -(a * cf - b * cr) / (m * vx) - vx,  //
      -(a * cf - b * cr) / (iz * vx), -(a * a * cf + b * b * cr) / (iz * vx);
  const Eigen::Vector2d B(cf / m, a * cf / iz);
  if (dt > 0) {
    const Eigen::Matrix2d Phi = Eigen::Matrix2d::Identity() + A * dt;
    x_ = Phi * x_ + B * steer * dt;
    Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
    Q(0, 0) = o_.q_vy * dt;
    Q(1, 1) = o_.q_r * dt;
    p_ = Phi * p_ * Phi.transpose() + Q;
  }
  // Measurements: yaw rate, and ay_cg through the linear tires.
  const Eigen::RowVector2d h_ay(A(0, 0), A(0, 1) + vx);  // (Fyf + Fyr)/m = vy' + r vx
  const double ay_pred = h_ay.dot(x_) + B(0) * steer;
  const bool have_r = std::isfinite(s.yaw_rate), have_ay = std::isfinite(s.ay);
  auto correct = [&](const Eigen::RowVector2d& h, double y, double r) {
    const double S = h.dot(p_ * h.transpose()) + r;
    if (!(S > 0)) return false;
    const Eigen::Vector2d K = p_ * h.transpose() / S;
    x_ += K * y;
    const Eigen::Matrix2d I_KH = Eigen::Matrix2d::Identity() - K * h;
    p_ = I_KH * p_ * I_KH.transpose() + K * r * K.transpose();  // Joseph form
    return true;
  };
  bool ok = true;
  // Sequential updates (the measurement noises are independent).
  if (have_ay) ok = correct(h_ay, le.ay_cg - ay_pred, o_.r_ay) && ok;
  if (have_r) ok = correct(Eigen::RowVector2d(0, 1), s.yaw_rate - x_(1), o_.r_yaw) && ok;
  if (!ok || !x_.allFinite() || !p_.allFinite() || std::abs(x_(0)) > 50 || std::abs(x_(1)) > 10) {
    out.ok = false;
    out.reinitialised = true;
    out.message = "linear_kf: non-finite or implausible state; restarted from the measurements";
    x_ << 0.0, have_r ? s.yaw_rate : 0.0;
    p_ = Eigen::Matrix2d::Zero();
    p_(0, 0) = o_.p0_vy;
    p_(1, 1) = std::max(o_.r_yaw, 1e-4);
    r_dot_ = 0;
  }
  p_ = 0.5 * (p_ + p_.transpose());
  // Yaw acceleration from the filtered yaw rate, low-passed.
  if (dt > 0 && !out.reinitialised) {
    const double raw = (x_(1) - r_prev_) / dt;
    r_dot_ += (raw - r_dot_) * dt / (o_.yaw_accel_tau_s + dt);
  }
  r_prev_ = x_(1);
  const double L = v_.wheelbase_m(), cd = std::max(std::cos(steer), 0.5);
  const double may = m * le.ay_cg;
  const double fyf = (b * may + iz * r_dot_) / (L * cd), fyr = (a * may - iz * r_dot_) / L;
  const double var_rdot = 2 * p_(1, 1) / std::max(o_.yaw_accel_tau_s + dt, 1e-3) / std::max(dt, 1e-3);
  const double var_f = (std::pow(b * m / L, 2) * o_.r_ay + std::pow(iz / L, 2) * var_rdot) / (cd * cd);
  const double var_r = std::pow(a * m / L, 2) * o_.r_ay + std::pow(iz / L, 2) * var_rdot;
  for (int w = 0; w < kNumWheels; ++w) {
    const bool front = IsFront(w);
    const int other = front ? (w == kFL ? kFR : kFL) : (w == kRL ? kRR : kRL);
    const double mine = std::pow(le.fz[w], o_.split_exponent), theirs = std::pow(le.fz[other], o_.split_exponent);
    const double share = mine / (mine + theirs);
    TireState& t = out.tires[w];
    t.fy_n = share * (front ? fyf : fyr);
    t.var_fy = share * share * (front ? var_f : var_r);
    t.alpha_rad = SlipAngle(w, vx_meas, steer);
    t.var_alpha = p_(0, 0) / (vx * vx);
    t.fz_n = le.fz[w];
    t.var_fz = le.var_fz[w];
  }
  out.vx = vx_meas;
  out.var_vx = o_.r_vx;
  out.vy = x_(0);
  out.r = x_(1);
  out.beta = std::atan2(x_(0), vx_meas);
  out.var_beta = p_(0, 0) / (vx_meas * vx_meas + x_(0) * x_(0));
  out.cov_body = {o_.r_vx, 0, 0, 0, p_(0, 0), p_(0, 1), 0, p_(1, 0), p_(1, 1)};
  return out;
}

}  // namespace mubench
