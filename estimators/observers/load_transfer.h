#pragma once
// Block 1 of Doumiati et al. (2009): vertical tire loads from the static load
// and the longitudinal and lateral load transfer.
//   Fz = m g b/(2L) (front) or m g a/(2L) (rear)
//        -/+ m ax h / (2L)                                        front / rear
//        -/+ [K_axle phi + C_axle phi' + m_axle ay_cg h_rc] / track  left / right
// The roll angle phi comes from the suspension deflections when the dataset has
// them (sin phi = (defl_right - defl_left) / track, both axles averaged);
// otherwise from the roll model Ix phi'' = m ay_m (h - h_rc) - K phi - C phi'
// driven by the measured lateral acceleration (which contains g sin phi, so
// the model needs no separate gravity term), with the roll-rate gyro pulling
// phi' when present. ay_cg = ay_m - g sin(phi).
#include <array>
#include <string>
#include <vector>

#include "core/sensor_sample.h"
#include "core/vehicle_params.h"

namespace mubench {

struct LoadEstimate {
  std::array<double, kNumWheels> fz{};
  std::array<double, kNumWheels> var_fz{};
  double roll = 0, roll_rate = 0;  ///< rad, rad/s
  double ay_cg = 0;                ///< lateral acceleration of the cg without gravity (m/s^2)
};

class LoadTransfer {
 public:
  struct Options {
    double ay_noise_mps2 = 0.05;  ///< sensor noise used for the load variance (m/s^2)
    double ax_noise_mps2 = 0.05;  ///< (m/s^2)
    double roll_rate_blend_s = 0.5;  ///< time constant pulling the gyro-integrated roll towards the model's (s)
  };
  LoadTransfer() = default;
  explicit LoadTransfer(const Options& o) : o_(o) {}
  void Reset(const VehicleParams& v);
  LoadEstimate Update(const SensorSample& s, double dt);

 private:
  Options o_;
  VehicleParams v_;
  double phi_ = 0, phi_dot_ = 0;
};

}  // namespace mubench
