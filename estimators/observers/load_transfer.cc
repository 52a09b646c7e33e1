#include "estimators/observers/load_transfer.h"

#include <algorithm>
#include <cmath>

namespace mubench {

void LoadTransfer::Reset(const VehicleParams& v) {
  v_ = v;
  phi_ = phi_dot_ = 0;
}

LoadEstimate LoadTransfer::Update(const SensorSample& s, double dt) {
  const double m = v_.mass_kg, g = kGravity, h = v_.cg_height_m, hrc = v_.roll_axis_height_m;
  const double kf = v_.roll_stiffness_front_nm_per_rad, kr = v_.roll_stiffness_rear_nm_per_rad, k = kf + kr;
  const double c = v_.roll_damping_nms_per_rad;
  const double ay_m = std::isfinite(s.ay) ? s.ay : 0.0;
  const double ax_m = std::isfinite(s.ax) ? s.ax : 0.0;
  bool have_defl = true;
  for (double d : s.defl) have_defl = have_defl && std::isfinite(d);
  if (have_defl) {
    const double sf = (s.defl[kFR] - s.defl[kFL]) / v_.track_front_m;
    const double sr = (s.defl[kRR] - s.defl[kRL]) / v_.track_rear_m;
    const double phi = std::asin(std::clamp(0.5 * (sf + sr), -0.5, 0.5));
    phi_dot_ = dt > 0 ? (phi - phi_) / dt : 0.0;
    if (std::isfinite(s.roll_rate)) phi_dot_ = s.roll_rate;
    phi_ = phi;
  } else {
    // Roll model, semi-implicit Euler (stable for any dt below the roll period).
    const double acc = (m * ay_m * (h - hrc) - k * phi_ - c * phi_dot_) / v_.roll_inertia_kgm2;
    const double model_rate = phi_dot_ + dt * acc;
    double model_phi = phi_ + dt * model_rate;
    if (std::isfinite(s.roll_rate)) {
      // Gyro integration, pulled towards the model against drift and bias.
      const double gyro_phi = phi_ + dt * s.roll_rate;
      const double w = std::min(1.0, dt / o_.roll_rate_blend_s);
      model_phi = (1 - w) * gyro_phi + w * model_phi;
      phi_dot_ = s.roll_rate;
    } else {
      phi_dot_ = model_rate;
    }
    phi_ = model_phi;
  }
  LoadEstimate e;
  e.roll = phi_;
  e.roll_rate = phi_dot_;
  e.ay_cg = ay_m - g * std::sin(phi_);
  const double L = v_.wheelbase_m();
  const double m_front = m * v_.cg_to_rear_axle_m / L, m_rear = m - m_front;
  const double c_front = c * kf / k, c_rear = c - c_front;
  const double d_long = m * ax_m * h / L;
  const double d_f = (kf * phi_ + c_front * phi_dot_ + m_front * e.ay_cg * hrc) / v_.track_front_m;
  const double d_r = (kr * phi_ + c_rear * phi_dot_ + m_rear * e.ay_cg * hrc) / v_.track_rear_m;
  // Variance from the accelerometer noise through the steady-state transfer.
  const double lat_gain = m * h / v_.track_front_m * 0.5;
  const double var = lat_gain * lat_gain * o_.ay_noise_mps2 * o_.ay_noise_mps2 +
                     std::pow(m * h / (2 * L) * o_.ax_noise_mps2, 2);
  for (int w = 0; w < kNumWheels; ++w) {
    const bool front = IsFront(w), left = IsLeft(w);
    const double fz = v_.static_load_n(w) + (front ? -0.5 : 0.5) * d_long + (left ? -1.0 : 1.0) * (front ? d_f : d_r);
    e.fz[w] = std::max(fz, 1.0);
    e.var_fz[w] = var;
  }
  return e;
}

}  // namespace mubench
