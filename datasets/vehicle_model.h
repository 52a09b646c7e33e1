#pragma once
// The simulator's vehicle: a planar four-wheel body (vx, vy, yaw rate) with roll
// dynamics, load transfer and four spinning wheels, integrated by fixed-step RK4.
//
// Vertical loads (per tire):
//   Fz = static - / + m ax h / (2 L)                                   (front / rear)
//        - / + [(K_axle phi + C_axle phi_dot) + m_axle ay h_rc] / track  (left / right)
// with phi the roll angle (positive: right side down, ISO 8855), K and C the
// axle's roll stiffness and damping, m_axle the axle's share of the mass and
// h_rc the roll axis height. ax and ay are the accelerations of the previous
// step (a one-step lag that removes the algebraic loop; at >= 1 kHz it is far
// below the suspension's time constants).
// Roll:  I_x phi'' = m ay (h - h_rc) + m g (h - h_rc) sin(phi) - K phi - C phi'.
// Wheels: I_w omega' = T_drive - T_brake - R Fx - R f_rr Fz.
// Drive torque per wheel comes from the driver (ChassisParams::drive_share_front).
// The tires' aligning moments are computed for the outputs (at the recorded
// samples) but left out of the yaw balance, as in most planar models: they are
// a few per cent of the forces' yaw moment, and the signals recorded before
// the moments existed stay bit for bit what they were.
#include <array>
#include <memory>

#include "core/tire_model.h"
#include "core/vehicle_params.h"
#include "core/wheels.h"
#include "datasets/road.h"

namespace mubench {

/// Simulator-only parameters (not part of the dataset format).
struct ChassisParams {
  double wheel_inertia_kgm2 = 1.0;        ///< per wheel, including its share of the driveline
  double drag_area_m2 = 0.65;             ///< Cd A
  double air_density_kg_m3 = 1.2;
  double rolling_resistance = 0.010;      ///< f_rr, times Fz
  double ride_rate_n_per_m = 30000.0;     ///< per wheel, for the deflection sensors
  double brake_share_front = 0.65;        ///< of the brake torque
  double drive_share_front = 1.0;         ///< of the drive torque: 1 front-wheel drive, 0 rear, between: all-wheel (fixed split, open differentials)
  double min_slip_speed_mps = 3.0;        ///< speed floor in slip denominators (no standstill)
};

struct VehicleState {
  double x_m = 0, y_m = 0, psi_rad = 0;    ///< world position of the cg and heading
  double vx = 0, vy = 0, r = 0;            ///< body-frame velocity (m/s) and yaw rate (rad/s)
  double phi = 0, phi_dot = 0;             ///< roll angle (rad) and rate (rad/s)
  std::array<double, kNumWheels> omega{};  ///< wheel speeds (rad/s)
  double distance_m = 0;                   ///< odometer of the cg along the drive
};

struct Controls {
  double steer_rad = 0;                          ///< front road-wheel angle
  double steer_rate_rad_s = 0;                   ///< its rate (for the steering friction of steer_torque)
  std::array<double, kNumWheels> drive_nm{};     ///< drive torque per wheel
  std::array<double, kNumWheels> brake_nm{};     ///< brake torque per wheel (>= 0)
};

/// Everything the sensors and the truth columns need at one instant.
struct VehicleOutputs {
  double ax = 0, ay = 0;  ///< cg acceleration in the body frame (m/s^2), no gravity
  std::array<double, kNumWheels> fx{}, fy{}, fz{}, alpha{}, kappa{}, mu{};
  /// Aligning moments (TireForces::mz_nm; NaN for a tire without one). They are
  /// outputs only: the body's yaw balance has the forces' moments alone.
  std::array<double, kNumWheels> mz{};
  /// The tire's peak |F| / Fz at its load on this road (TireModel::PeakFriction):
  /// the road's mu unless the tire's peak depends on load or on sliding.
  std::array<double, kNumWheels> peak_mu{};
  std::array<double, kNumWheels> deflection_m{};
};

class VehicleModel {
 public:
  VehicleModel(const VehicleParams& vehicle, const ChassisParams& chassis, const TireModel& tire_front,
               const TireModel& tire_rear, const Road& road);

  /// Advances the state by dt with controls held constant (RK4). With `at_start`,
  /// also gives the outputs at the state before the step (what Evaluate(s, u)
  /// gives, taken from the first RK4 stage instead of a fifth evaluation).
  void Step(VehicleState& s, const Controls& u, double dt, VehicleOutputs* at_start = nullptr);
  /// Forces, loads, slips and accelerations at state s (uses the lagged accelerations).
  VehicleOutputs Evaluate(const VehicleState& s, const Controls& u) const;
  /// Sets the lagged accelerations used by the load transfer (e.g. at a start).
  void SetLoadTransferAccelerations(double ax, double ay) { ax_lt_ = ax; ay_lt_ = ay; }

  const VehicleParams& vehicle() const { return v_; }

  struct Derivative;  ///< time derivative of VehicleState (used by the integrator)

 private:
  // cd, sd: cosine and sine of the steering angle (constant over a step). With
  // `out`: the accelerations, and with `wheels` also the per-wheel outputs.
  Derivative Deriv(const VehicleState& s, const Controls& u, double cd, double sd, VehicleOutputs* out,
                   bool wheels = true) const;

  VehicleParams v_;
  ChassisParams c_;
  const TireModel* tire_[2];  // front, rear
  const Road* road_;
  // Per wheel, from v_ (constant): static load, position of the contact point, track.
  std::array<double, kNumWheels> static_load_n_{}, x_m_{}, y_m_{}, track_m_{};
  double ax_lt_ = 0, ay_lt_ = 0;
};

}  // namespace mubench
