#pragma once
// `linear_kf`: the textbook linear single-track Kalman filter, the baseline any
// sideslip observer must beat. States [vy, r]; inputs vx (measured) and steer;
// linear axle tires with the dataset's nominal cornering stiffnesses (two
// tires per axle):
//   alpha_f = delta - (vy + a r)/vx,  alpha_r = -(vy - b r)/vx
//   Fyf = 2 Cf alpha_f,  Fyr = 2 Cr alpha_r
//   vy' = (Fyf + Fyr)/m - r vx,  r' = (a Fyf - b Fyr)/Iz
// measurements: yaw rate and ay_cg = (Fyf + Fyr)/m. Discretised by Euler at
// each step's dt (the matrices change with vx).
// Its outputs do not come from its linear tire, which would hide every
// saturation: the axle forces are Newton-Euler from the measured ay_cg and the
// yaw acceleration (the derivative of its yaw-rate estimate, low-passed),
//   Fyf cos(delta) = (b m ay + Iz r') / L,  Fyr = (a m ay - Iz r') / L,
// split left/right by Fz^e like the other filters; the slip angles from its
// vy, r and steer at each contact point; the loads from block 1.
#include <array>
#include <string>

#include <Eigen/Core>

#include "core/observer.h"
#include "core/options.h"
#include "estimators/observers/load_transfer.h"

namespace mubench {

struct LinearKfOptions {
  double q_vy = 0.05;        ///< process noise density of vy ((m/s^2)^2 s)
  double q_r = 0.01;         ///< of the yaw rate ((rad/s^2)^2 s)
  double r_yaw = 1.5e-5;     ///< yaw-rate measurement variance ((rad/s)^2)
  double r_ay = 0.0025;      ///< lateral-acceleration measurement variance ((m/s^2)^2)
  double r_vx = 0.0025;      ///< variance of the speed input, reported for vx ((m/s)^2)
  double p0_vy = 0.25;       ///< initial variance of vy ((m/s)^2)
  double yaw_accel_tau_s = 0.05;  ///< low-pass time constant of the yaw acceleration (s)
  double split_exponent = 0.7;    ///< left/right split of an axle force by Fz^e shares (1: load ratio)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class LinearKfObserver : public Observer {
 public:
  explicit LinearKfObserver(const LinearKfOptions& o) : o_(o) {}
  void Reset(const VehicleParams& vehicle) override;
  TireStates Update(const SensorSample& s) override;

  const Eigen::Vector2d& state() const { return x_; }
  const Eigen::Matrix2d& covariance() const { return p_; }

 private:
  double SlipAngle(int wheel, double vx, double steer) const;

  LinearKfOptions o_;
  VehicleParams v_;
  LoadTransfer loads_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Identity();
  double t_prev_ = kNaN, r_prev_ = 0, r_dot_ = 0;
};

}  // namespace mubench
