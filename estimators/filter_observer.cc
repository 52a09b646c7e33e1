#include "estimators/filter_observer.h"

#include <cmath>

#include <fmt/format.h>

namespace mubench {

void KalmanOptions::Bind(OptionBinder& b) {
  b.Add("q_vx", &q_vx, "process noise density of vx ((m/s^2)^2 s)");
  b.Add("q_vy", &q_vy, "process noise density of vy ((m/s^2)^2 s)");
  b.Add("q_r", &q_r, "process noise density of the yaw rate ((rad/s^2)^2 s)");
  b.Add("q_force", &q_force, "process noise density of each axle force (N^2/s)");
  b.Add("q_mu", &q_mu, "process noise density of each axle mu (1/s; ekf_mu, ukf_mu)");
  b.Add("r_yaw", &r_yaw, "yaw-rate measurement variance ((rad/s)^2)");
  b.Add("r_ay", &r_ay, "lateral-acceleration measurement variance ((m/s^2)^2)");
  b.Add("r_vx", &r_vx, "speed measurement variance ((m/s)^2)");
  b.Add("p0_force", &p0_force, "initial variance of the axle forces (N^2)");
  b.Add("p0_mu", &p0_mu, "initial variance of mu (ekf_mu, ukf_mu)");
  b.Add("mu_init", &mu_init, "initial mu (ekf_mu, ukf_mu)");
  b.Add("ukf_alpha", &ukf_alpha, "UKF sigma-point spread");
  b.Add("ukf_beta", &ukf_beta, "UKF prior parameter (2 for a Gaussian)");
  b.Add("ukf_kappa", &ukf_kappa, "UKF secondary scaling");
  b.Add("split_exponent", &split_exponent, "left/right split of an axle force by Fz^e (1: load ratio)");
}

bool KalmanOptions::IsValid(std::string* error) const {
  for (double v : {q_vx, q_vy, q_r, q_force, q_mu, r_yaw, r_ay, r_vx, p0_force, p0_mu})
    if (!(v > 0)) {
      if (error) *error = "noise variances must be positive";
      return false;
    }
  if (!(ukf_alpha > 0) || !(mu_init > 0) || !(split_exponent >= 0 && split_exponent <= 2)) {
    if (error) *error = "ukf_alpha and mu_init must be positive, split_exponent in [0, 2]";
    return false;
  }
  return true;
}

FMat FilterObserver::ProcessNoise(double dt) const {
  FMat q = FMat::Zero();
  q(fx::kVx, fx::kVx) = o_.q_vx * dt;
  q(fx::kVy, fx::kVy) = o_.q_vy * dt;
  q(fx::kR, fx::kR) = o_.q_r * dt;
  q(fx::kP1, fx::kP1) = q(fx::kP2, fx::kP2) = (mu_mode_ ? o_.q_mu : o_.q_force) * dt;
  return q;
}

MVec FilterObserver::MeasurementVariance() const { return MVec(o_.r_yaw, o_.r_ay, o_.r_vx); }

FMat FilterObserver::InitialCovariance() const {
  FMat p = FMat::Zero();
  p(fx::kVx, fx::kVx) = 1.0;
  p(fx::kVy, fx::kVy) = 1.0;
  p(fx::kR, fx::kR) = 0.01;
  p(fx::kP1, fx::kP1) = p(fx::kP2, fx::kP2) = mu_mode_ ? o_.p0_mu : o_.p0_force;
  return p;
}

void FilterObserver::Clamp() {
  if (mu_mode_)
    for (int i : {fx::kP1, fx::kP2}) x_(i) = std::clamp(x_(i), 0.01, 2.0);
  p_ = 0.5 * (p_ + p_.transpose());
}

void FilterObserver::Reset(const VehicleParams& vehicle) {
  v_ = vehicle;
  model_ = std::make_unique<FilterModel>(vehicle, mu_mode_, o_.split_exponent);
  loads_.Reset(vehicle);
  t_prev_ = kNaN;
  x_ = FVec::Zero();
  if (mu_mode_) x_(fx::kP1) = x_(fx::kP2) = o_.mu_init;
  p_ = InitialCovariance();
}

TireStates FilterObserver::Update(const SensorSample& s) {
  TireStates out;
  const bool first = std::isnan(t_prev_);
  const double dt = first ? 0.0 : s.t - t_prev_;
  t_prev_ = s.t;
  const LoadEstimate le = loads_.Update(s, dt > 0 ? dt : 1.0 / 426.0);
  FilterInputs u;
  u.ax = std::isfinite(s.ax) ? s.ax : 0.0;
  u.steer = std::isfinite(s.steer) ? s.steer : 0.0;
  u.dt = dt;
  u.fz = le.fz;
  if (first) {
    x_(fx::kVx) = std::isfinite(s.vx) ? s.vx : 10.0;
    x_(fx::kR) = std::isfinite(s.yaw_rate) ? s.yaw_rate : 0.0;
  }
  std::string msg;
  bool ok = true;
  if (dt > 0) ok = Predict(u, &msg);
  const MVec z(s.yaw_rate, le.ay_cg, s.vx);
  const std::array<bool, fx::kM> mask = {std::isfinite(s.yaw_rate), std::isfinite(s.ay), std::isfinite(s.vx)};
  if (ok) ok = Correct(z, mask, u, &msg);
  // A state no car reaches is a diverged filter, as is a non-finite one.
  const bool plausible = std::abs(x_(fx::kVx)) < 150.0 && std::abs(x_(fx::kVy)) < 50.0 && std::abs(x_(fx::kR)) < 10.0;
  if (ok && !plausible) msg = "implausible state (filter diverged)";
  if (!ok || !plausible || !x_.allFinite() || !p_.allFinite()) {
    // Numerical trouble: a status, then a fresh start from the measurements.
    out.ok = false;
    out.message = msg.empty() ? "non-finite state" : msg;
    x_ = FVec::Zero();
    x_(fx::kVx) = std::isfinite(s.vx) ? s.vx : 10.0;
    if (mu_mode_) x_(fx::kP1) = x_(fx::kP2) = o_.mu_init;
    p_ = InitialCovariance();
  }
  Clamp();
  for (int w = 0; w < kNumWheels; ++w) {
    double fy, alpha;
    FVec dfy, dalpha;
    model_->Tire(x_, u, w, &fy, &alpha, &dfy, &dalpha);
    TireState& t = out.tires[w];
    t.fy_n = fy;
    t.alpha_rad = alpha;
    t.var_fy = dfy.dot(p_ * dfy);
    t.var_alpha = dalpha.dot(p_ * dalpha);
    t.fz_n = le.fz[w];
    t.var_fz = le.var_fz[w];
  }
  const double vx = x_(fx::kVx), vy = x_(fx::kVy);
  out.vx = vx;
  out.var_vx = p_(fx::kVx, fx::kVx);
  out.beta = std::atan2(vy, vx);
  const double d2 = vx * vx + vy * vy;
  Eigen::Vector2d g(-vy / d2, vx / d2);
  out.var_beta = g.dot(p_.block<2, 2>(0, 0) * g);
  return out;
}

}  // namespace mubench
