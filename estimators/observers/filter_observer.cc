#include "estimators/observers/filter_observer.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mubench {

void KalmanOptions::Bind(OptionBinder& b) {
  b.Add("q_vx", &q_vx, "process noise density of vx ((m/s^2)^2 s)");
  b.Add("q_vy", &q_vy, "process noise density of vy ((m/s^2)^2 s)");
  b.Add("q_r", &q_r, "process noise density of the yaw rate ((rad/s^2)^2 s)");
  b.Add("q_force", &q_force, "process noise density of each axle force about the nominal tire (N^2/s)");
  b.Add("q_scale", &q_scale, "process noise density of each cornering stiffness scale (1/s)");
  b.Add("q_mu", &q_mu, "process noise density of each axle friction state where its tire is beyond the linear range (1/s)");
  b.Add("q_mu_idle", &q_mu_idle, "... and where it is in the linear range (1/s)");
  b.Add("r_yaw", &r_yaw, "yaw-rate measurement variance ((rad/s)^2)");
  b.Add("r_ay", &r_ay, "lateral-acceleration measurement variance ((m/s^2)^2)");
  b.Add("r_vx", &r_vx, "speed measurement variance ((m/s)^2)");
  b.Add("p0_vy", &p0_vy, "initial variance of vy ((m/s)^2)");
  b.Add("p0_force", &p0_force, "initial variance of the axle forces (N^2)");
  b.Add("p0_scale", &p0_scale, "initial variance of the cornering stiffness scales (1)");
  b.Add("p0_mu", &p0_mu, "initial variance of the friction states, also their ceiling (1)");
  b.Add("mu_init", &mu_init, "initial friction of the nominal tire (1)");
  b.Add("q_bias_yaw", &q_bias_yaw, "random-walk density of the gyro bias state ((rad/s)^2/s)");
  b.Add("q_bias_ay", &q_bias_ay, "random-walk density of the lateral accelerometer bias state ((m/s^2)^2/s)");
  b.Add("q_bias_ax", &q_bias_ax, "random-walk density of the longitudinal accelerometer bias state ((m/s^2)^2/s)");
  b.Add("q_bias_steer", &q_bias_steer, "random-walk density of the steering offset state (rad^2/s)");
  b.Add("p0_bias_yaw", &p0_bias_yaw, "initial variance of the gyro bias ((rad/s)^2)");
  b.Add("p0_bias_accel", &p0_bias_accel, "initial variance of each accelerometer bias ((m/s^2)^2)");
  b.Add("p0_bias_steer", &p0_bias_steer, "initial variance of the steering offset (rad^2)");
  b.Add("ukf_alpha", &ukf_alpha, "UKF sigma-point spread");
  b.Add("ukf_beta", &ukf_beta, "UKF prior parameter (2 for a Gaussian)");
  b.Add("ukf_kappa", &ukf_kappa, "UKF secondary scaling");
  tire.Bind(b);
  b.Add("monitor", &monitor, "consistency monitor: re-initialise when the innovations stay out of their bounds");
  b.Add("monitor_window", &monitor_window, "steps over which the monitor averages the NIS");
  b.Add("monitor_clip", &monitor_clip, "per-step NIS cap before averaging (one outlier alone cannot trigger)");
  b.Add("monitor_threshold", &monitor_threshold, "mean NIS per measurement over the window that triggers a re-initialisation");
}

bool KalmanOptions::IsValid(std::string* error) const {
  for (double v : {q_vx, q_vy, q_r, q_force, q_scale, q_mu, q_mu_idle, r_yaw, r_ay, r_vx, p0_vy, p0_force, p0_scale, p0_mu, q_bias_yaw,
                   q_bias_ay, q_bias_ax, q_bias_steer, p0_bias_yaw, p0_bias_accel, p0_bias_steer})
    if (!(v > 0)) {
      if (error) *error = "noise variances must be positive";
      return false;
    }
  if (!(ukf_alpha > 0) || !(mu_init >= FilterModel::kMinMu && mu_init <= FilterModel::kMaxMu)) {
    if (error) *error = fmt::format("ukf_alpha must be positive and mu_init in [{}, {}]", FilterModel::kMinMu, FilterModel::kMaxMu);
    return false;
  }
  if (monitor_window < 4 || !(monitor_clip > 0) || !(monitor_threshold > 1)) {
    if (error) *error = "monitor_window must be at least 4, monitor_clip positive and monitor_threshold above 1";
    return false;
  }
  return tire.IsValid(error);
}

FMat FilterObserver::ProcessNoise(double dt) const {
  FMat q = FMat::Zero();
  q(fx::kVx, fx::kVx) = o_.q_vx * dt;
  q(fx::kVy, fx::kVy) = o_.q_vy * dt;
  q(fx::kR, fx::kR) = o_.q_r * dt;
  q(fx::kFyf, fx::kFyf) = q(fx::kFyr, fx::kFyr) = o_.q_force * dt;
  q(fx::kSf, fx::kSf) = q(fx::kSr, fx::kSr) = o_.q_scale * dt;
  // Friction moves only where the data shows the tire beyond its linear range:
  // elsewhere nothing observes it, and a free friction would soak up sensor
  // biases and tire-shape errors (the stiffness trap in friction form).
  q(fx::kMuf, fx::kMuf) = (o_.q_mu_idle + (o_.q_mu - o_.q_mu_idle) * mu_weight_[0]) * dt;
  q(fx::kMur, fx::kMur) = (o_.q_mu_idle + (o_.q_mu - o_.q_mu_idle) * mu_weight_[1]) * dt;
  // The biases move where the nominal tire is right (the linear range):
  // beyond it, a bias state would soak up the tire model's error at the limit.
  const double linear = 1.0 - std::max(mu_weight_[0], mu_weight_[1]);
  q(fx::kBr, fx::kBr) = linear * o_.q_bias_yaw * dt;
  q(fx::kBay, fx::kBay) = linear * o_.q_bias_ay * dt;
  q(fx::kBax, fx::kBax) = o_.q_bias_ax * dt;  // seen through vx, not the tire
  q(fx::kBd, fx::kBd) = linear * o_.q_bias_steer * dt;
  return q;
}

MVec FilterObserver::MeasurementVariance() const { return MVec(o_.r_yaw, o_.r_ay, o_.r_vx); }

void FilterObserver::Reset(const VehicleParams& vehicle) {
  v_ = vehicle;
  model_ = std::make_unique<FilterModel>(vehicle, o_.tire);
  loads_.Reset(vehicle);
  t_prev_ = kNaN;
  x_ = FVec::Zero();
  x_(fx::kSf) = x_(fx::kSr) = 1.0;
  x_(fx::kMuf) = x_(fx::kMur) = o_.mu_init;
  p_ = FMat::Identity();
  p_(fx::kBr, fx::kBr) = o_.p0_bias_yaw;
  p_(fx::kBay, fx::kBay) = p_(fx::kBax, fx::kBax) = o_.p0_bias_accel;
  p_(fx::kBd, fx::kBd) = o_.p0_bias_steer;
  nis_ring_.assign(static_cast<std::size_t>(o_.monitor_window), 0.0);
  dof_ring_.assign(static_cast<std::size_t>(o_.monitor_window), 0);
  nis_sum_ = 0;
  nis_dof_sum_ = 0;
  step_ = 0;
  reinits_ = 0;
  nis_ = 0;
  nis_dof_ = 0;
}

void FilterObserver::Initialise(const SensorSample& s, const LoadEstimate& le, bool keep_scales) {
  const FVec old = x_;
  const FMat old_p = p_;
  x_ = FVec::Zero();
  // A re-initialisation keeps what the filter learnt of the car and its
  // sensors (stiffness scales, biases); a first start knows none of it.
  if (keep_scales)
    for (int i : {fx::kBr, fx::kBay, fx::kBax, fx::kBd}) x_(i) = old(i);
  x_(fx::kVx) = std::isfinite(s.vx) ? s.vx : 10.0;
  x_(fx::kR) = std::isfinite(s.yaw_rate) ? s.yaw_rate - x_(fx::kBr) : 0.0;
  // Axle forces from the measured lateral acceleration, split by the static
  // weight distribution; vy from nothing (zero, with a wide variance).
  const double L = v_.wheelbase_m();
  const double may = std::isfinite(le.ay_cg) ? v_.mass_kg * le.ay_cg : 0.0;  // le is from the de-biased accelerometers
  x_(fx::kFyf) = may * v_.cg_to_rear_axle_m / L;
  x_(fx::kFyr) = may * v_.cg_to_front_axle_m / L;
  x_(fx::kSf) = keep_scales ? old(fx::kSf) : 1.0;
  x_(fx::kSr) = keep_scales ? old(fx::kSr) : 1.0;
  x_(fx::kMuf) = x_(fx::kMur) = o_.mu_init;
  p_ = FMat::Zero();
  p_(fx::kVx, fx::kVx) = std::max(o_.r_vx, 0.01);
  p_(fx::kVy, fx::kVy) = o_.p0_vy;
  p_(fx::kR, fx::kR) = std::max(o_.r_yaw, 1e-4);
  p_(fx::kFyf, fx::kFyf) = p_(fx::kFyr, fx::kFyr) = o_.p0_force;
  p_(fx::kSf, fx::kSf) = p_(fx::kSr, fx::kSr) = o_.p0_scale;
  p_(fx::kMuf, fx::kMuf) = p_(fx::kMur, fx::kMur) = o_.p0_mu;
  p_(fx::kBr, fx::kBr) = keep_scales ? old_p(fx::kBr, fx::kBr) : o_.p0_bias_yaw;
  p_(fx::kBay, fx::kBay) = keep_scales ? old_p(fx::kBay, fx::kBay) : o_.p0_bias_accel;
  p_(fx::kBax, fx::kBax) = keep_scales ? old_p(fx::kBax, fx::kBax) : o_.p0_bias_accel;
  p_(fx::kBd, fx::kBd) = keep_scales ? old_p(fx::kBd, fx::kBd) : o_.p0_bias_steer;
  std::fill(nis_ring_.begin(), nis_ring_.end(), 0.0);
  std::fill(dof_ring_.begin(), dof_ring_.end(), 0);
  nis_sum_ = 0;
  nis_dof_sum_ = 0;
  step_ = 0;
}

void FilterObserver::Constrain(const FilterInputs& u) {
  // Projection of the slow states onto their physical ranges. Friction is at
  // least what the axle uses now (the one model-free bound, mu >= |F| / Fz).
  const double fzf = u.fz[kFL] + u.fz[kFR], fzr = u.fz[kRL] + u.fz[kRR];
  const double use_f = fzf > 0 ? std::abs(x_(fx::kFyf)) / fzf : 0.0, use_r = fzr > 0 ? std::abs(x_(fx::kFyr)) / fzr : 0.0;
  x_(fx::kSf) = std::clamp(x_(fx::kSf), FilterModel::kMinScale, FilterModel::kMaxScale);
  x_(fx::kSr) = std::clamp(x_(fx::kSr), FilterModel::kMinScale, FilterModel::kMaxScale);
  x_(fx::kMuf) = std::clamp(x_(fx::kMuf), std::min(std::max(FilterModel::kMinMu, use_f), FilterModel::kMaxMu), FilterModel::kMaxMu);
  x_(fx::kMur) = std::clamp(x_(fx::kMur), std::min(std::max(FilterModel::kMinMu, use_r), FilterModel::kMaxMu), FilterModel::kMaxMu);
  x_(fx::kBr) = std::clamp(x_(fx::kBr), -FilterModel::kMaxGyroBias, FilterModel::kMaxGyroBias);
  x_(fx::kBay) = std::clamp(x_(fx::kBay), -FilterModel::kMaxAccelBias, FilterModel::kMaxAccelBias);
  x_(fx::kBax) = std::clamp(x_(fx::kBax), -FilterModel::kMaxAccelBias, FilterModel::kMaxAccelBias);
  x_(fx::kBd) = std::clamp(x_(fx::kBd), -FilterModel::kMaxSteerOffset, FilterModel::kMaxSteerOffset);
  p_ = 0.5 * (p_ + p_.transpose());
  // Unobserved slow states (driving straight) would grow without limit; their
  // variance is held at its prior by scaling the row and column (keeps P
  // positive definite).
  for (int i : {fx::kSf, fx::kSr, fx::kMuf, fx::kMur}) {
    const double ceiling = i == fx::kSf || i == fx::kSr ? o_.p0_scale : o_.p0_mu;
    if (p_(i, i) > ceiling) {
      const double c = std::sqrt(ceiling / p_(i, i));
      p_.row(i) *= c;
      p_.col(i) *= c;
    }
  }
}

bool FilterObserver::MonitorTrips() {
  if (!o_.monitor) return false;
  const std::size_t slot = static_cast<std::size_t>(step_ % o_.monitor_window);
  const double v = nis_dof_ > 0 && std::isfinite(nis_) ? std::min(nis_, o_.monitor_clip) : 0.0;
  nis_sum_ += v - nis_ring_[slot];
  nis_dof_sum_ += nis_dof_ - dof_ring_[slot];
  nis_ring_[slot] = v;
  dof_ring_[slot] = nis_dof_;
  ++step_;
  if (step_ < o_.monitor_window || nis_dof_sum_ <= 0) return false;
  return nis_sum_ / nis_dof_sum_ > o_.monitor_threshold;
}

TireStates FilterObserver::Update(const SensorSample& s) {
  TireStates out;
  const bool first = std::isnan(t_prev_);
  const double dt = first ? 0.0 : s.t - t_prev_;
  t_prev_ = s.t;
  // The loads from the accelerometers less the biases the filter has learnt
  // (before this step's correction); the filter's own measurement is the raw ay.
  SensorSample corrected = s;
  corrected.ax -= x_(fx::kBax);
  corrected.ay -= x_(fx::kBay);
  const double bias_ay = x_(fx::kBay);
  const LoadEstimate le = loads_.Update(corrected, dt > 0 ? dt : 1.0 / 426.0);
  FilterInputs u;
  u.ax = std::isfinite(s.ax) ? s.ax : 0.0;
  u.steer = std::isfinite(s.steer) ? s.steer : 0.0;
  u.dt = dt;
  u.fz = le.fz;
  model_->Prepare(&u);
  if (first) Initialise(s, le, false);
  std::string msg;
  bool ok = true;
  nis_ = 0;
  nis_dof_ = 0;
  for (int a = 0; a < 2; ++a) {
    // Secant stiffness below 90 % of the linear tire's: the tire bends; full weight at 60 %.
    const double ratio = model_->SecantRatio(x_, u, a == 0);
    mu_weight_[a] = std::clamp((0.9 - ratio) / 0.3, 0.0, 1.0);
  }
  if (dt > 0) ok = Predict(u, &msg);
  const MVec z(s.yaw_rate, le.ay_cg + bias_ay, s.vx);
  const std::array<bool, fx::kM> mask = {std::isfinite(s.yaw_rate), std::isfinite(s.ay), std::isfinite(s.vx)};
  if (ok) ok = Correct(z, mask, u, &msg);
  // A state no car reaches is a diverged filter, as is a non-finite one.
  const bool plausible = std::abs(x_(fx::kVx)) < 150.0 && std::abs(x_(fx::kVy)) < 50.0 && std::abs(x_(fx::kR)) < 10.0;
  if (ok && !plausible) msg = "implausible state (filter diverged)";
  if (!ok || !plausible || !x_.allFinite() || !p_.allFinite()) {
    // Numerical trouble: a status, then a fresh start from the measurements.
    out.ok = false;
    out.message = msg.empty() ? "non-finite state" : msg;
    out.reinitialised = true;
    Initialise(s, le, false);
    ++reinits_;
  } else if (MonitorTrips()) {
    out.reinitialised = true;
    out.message = fmt::format("consistency monitor: mean NIS per measurement above {} over {} steps; re-initialised",
                              o_.monitor_threshold, o_.monitor_window);
    Initialise(s, le, true);
    ++reinits_;
  }
  Constrain(u);
  residual_[0] = std::abs(model_->NominalAxleForce(x_, u, true) - x_(fx::kFyf));
  residual_[1] = std::abs(model_->NominalAxleForce(x_, u, false) - x_(fx::kFyr));
  const auto tires = model_->Tires(x_, u);
  for (int w = 0; w < kNumWheels; ++w) {
    const auto& o = tires[w];
    TireState& t = out.tires[w];
    t.fy_n = o.fy;
    t.alpha_rad = o.alpha;
    t.var_fy = o.dfy.dot(p_ * o.dfy);
    t.var_alpha = o.dalpha.dot(p_ * o.dalpha);
    t.fz_n = le.fz[w];
    t.var_fz = le.var_fz[w];
  }
  const double vx = x_(fx::kVx), vy = x_(fx::kVy);
  out.vx = vx;
  out.steer_torque = s.steer_torque;  // a production sensor (EPS): passed on for estimators of the front axle's moment
  out.var_vx = p_(fx::kVx, fx::kVx);
  out.beta = std::atan2(vy, vx);
  const double d2 = vx * vx + vy * vy;
  Eigen::Vector2d g(-vy / d2, vx / d2);
  out.var_beta = g.dot(p_.block<2, 2>(0, 0) * g);
  out.vy = vy;
  out.r = x_(fx::kR);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.cov_body[3 * i + j] = p_(i, j);
  return out;
}

}  // namespace mubench
