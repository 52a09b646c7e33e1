#pragma once
// The vehicle model both Kalman filters share (process and measurement models
// apart from the filters, as mherb/kalman does). A planar four-wheel model with
// named state indices:
//   x = [vx, vy, r, p1, p2]
//   forces mode (ekf, ukf):    p1, p2 = front and rear axle lateral force (N),
//                              random walks;
//   mu mode (ekf_mu, ukf_mu):  p1, p2 = front and rear axle friction mu,
//                              random walks; the axle forces are the sum of the
//                              Dugoff forces of its tires (seed eq. 2-4) at the
//                              kinematic slip angles and the block-1 loads.
// Process (Euler over dt):
//   vx' = ax_m + r vy,  vy' = (Fyf cos(delta) + Fyr)/m - r vx,
//   r'  = (a Fyf cos(delta) - b Fyr)/Iz,  p' = 0.
// Measurement: [yaw rate, ay_cg = (Fyf cos(delta) + Fyr)/m, vx].
// Slip angle of tire i: alpha = atan(v_lat / v_long) of its contact point in
// the wheel frame (the front wheels turned by delta). The split of an axle
// force between left and right is not observable from these sensors; it is
// taken as Fz_i^e / (Fz_l^e + Fz_r^e): e = 1 is the load ratio (right at the
// friction limit), e = 0.7 (default) follows the degressive growth of
// cornering stiffness with load in the linear range (load elasticity of
// C_alpha about 0.5-0.8 for passenger-car tires).
// Jacobians are exact, by automatic differentiation (ceres::Jet).
#include <array>

#include <Eigen/Core>

#include "core/vehicle_params.h"
#include "core/wheels.h"

namespace mubench {

namespace fx {
inline constexpr int kVx = 0, kVy = 1, kR = 2, kP1 = 3, kP2 = 4, kN = 5;
inline constexpr int kMeasYaw = 0, kMeasAy = 1, kMeasVx = 2, kM = 3;
}  // namespace fx

using FVec = Eigen::Matrix<double, fx::kN, 1>;
using FMat = Eigen::Matrix<double, fx::kN, fx::kN>;
using MVec = Eigen::Matrix<double, fx::kM, 1>;
using HMat = Eigen::Matrix<double, fx::kM, fx::kN>;

struct FilterInputs {
  double ax = 0;      ///< measured longitudinal acceleration (m/s^2)
  double steer = 0;   ///< road-wheel angle (rad)
  double dt = 0;      ///< step (s)
  std::array<double, kNumWheels> fz{};  ///< block-1 loads (N)
};

class FilterModel {
 public:
  /// split_exponent e: an axle force is shared as Fz_i^e / (Fz_l^e + Fz_r^e).
  FilterModel(const VehicleParams& v, bool mu_mode, double split_exponent = 0.7);
  bool mu_mode() const { return mu_mode_; }

  FVec f(const FVec& x, const FilterInputs& u) const;
  MVec h(const FVec& x, const FilterInputs& u) const;
  FMat F(const FVec& x, const FilterInputs& u) const;  ///< df/dx
  HMat H(const FVec& x, const FilterInputs& u) const;  ///< dh/dx

  /// Per-tire lateral force and slip angle, and their gradients in x.
  void Tire(const FVec& x, const FilterInputs& u, int wheel, double* fy, double* alpha, FVec* dfy, FVec* dalpha) const;

 private:
  template <typename T>
  void AxleForces(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, T* fyf, T* fyr) const;
  template <typename T>
  T SlipAngle(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int wheel) const;
  template <typename T>
  T TireForce(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int wheel) const;
  template <typename T>
  Eigen::Matrix<T, fx::kN, 1> fT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const;
  template <typename T>
  Eigen::Matrix<T, fx::kM, 1> hT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const;

  VehicleParams v_;
  bool mu_mode_;
  double split_exponent_;
};

}  // namespace mubench
