#pragma once
// The vehicle model both Kalman filters share (process and measurement models
// apart from the filters, as mherb/kalman does). A planar single-track model
// for the body with four-wheel kinematics and loads, and a nominal tire that
// ties the axle lateral forces to the slip angles, so that the sideslip is
// observable (docs/observers.md, "Why beta is observable"):
//
//   x = [vx, vy, r, Fyf, Fyr, sf, sr, muf, mur, br, bay, bax, bd]
//     vx, vy   body velocity at the cg (m/s)        r    yaw rate (rad/s)
//     Fyf, Fyr front and rear axle lateral force (N), tire frame
//     sf, sr   cornering stiffness scale per axle (1 = the dataset's nominal)
//     muf, mur friction coefficient per axle seen by the lateral force
//     br       yaw-rate gyro bias (rad/s)
//     bay, bax lateral and longitudinal accelerometer bias (m/s^2)
//     bd       steering-angle offset (rad, road wheel): delta = delta_m - bd
//
// Process (exact relaxation step over dt, Euler for the body):
//   vx' = (ax_m - bax) + r vy
//   vy' = (Fyf cos(delta) + Fyr)/m - r vx
//   r'  = (a Fyf cos(delta) - b Fyr)/Iz
//   Fy' = (vx / sigma) (F_axle(alpha, Fz; s, mu) - Fy)     (Doumiati et al. 2009)
//   s' = 0, mu' = 0, b' = 0                                  (slow random walks)
// F_axle is the sum over the axle's two tires of a brush (Fiala) tire with
// C_i = s C_nominal (Fz_i / Fz_static)^e, peak mu Fz_i, at the slip angle of
// each contact point. The nominal stiffness is the dataset's metadata; nothing
// comes from the simulator's truth.
// Measurement: [yaw rate = r + br, ay_cg = (Fyf cos(delta) + Fyr)/m + bay, vx]
// (docs/observers.md, "Sensor biases": when each bias is observable).
// Per-tire force: the axle force shared as the nominal tire shares it (the
// stiffness ratio in the linear range, the load ratio at the limit).
// Jacobians are exact, by automatic differentiation (ceres::Jet).
#include <array>
#include <string>

#include <Eigen/Core>

#include "core/friction_range.h"
#include "core/options.h"
#include "core/vehicle_params.h"
#include "core/wheels.h"

namespace mubench {

namespace fx {
inline constexpr int kVx = 0, kVy = 1, kR = 2, kFyf = 3, kFyr = 4, kSf = 5, kSr = 6, kMuf = 7, kMur = 8;
inline constexpr int kBr = 9, kBay = 10, kBax = 11, kBd = 12, kN = 13;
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
  /// Nominal cornering stiffness of each tire at its load (N/rad), filled by
  /// FilterModel::Prepare once per step; 0 = computed on each use.
  std::array<double, kNumWheels> c_load{};
  bool prepared = false;                 ///< Prepare filled the fields below
  double cos_steer = 1, sin_steer = 0;   ///< of `steer` (the measured angle; the state's offset is taken off in the model)
};

struct TireModelOptions {
  double relaxation_length_m = 0.2;  ///< sigma of the force relaxation (m)
  double load_exponent = 0.7;        ///< e in C_i ~ Fz_i^e (load elasticity of the cornering stiffness)
  double split_epsilon_rad = 0.01;   ///< the left/right share tends to the stiffness ratio below this slip (rad)
  std::string nominal_tire = "brush";  ///< brush (bends from the start) or dugoff (linear below half the grip)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

class FilterModel {
 public:
  FilterModel(const VehicleParams& v, const TireModelOptions& o);

  FVec f(const FVec& x, const FilterInputs& u) const;
  MVec h(const FVec& x, const FilterInputs& u) const;
  FMat F(const FVec& x, const FilterInputs& u) const;  ///< df/dx
  HMat H(const FVec& x, const FilterInputs& u) const;  ///< dh/dx

  /// Fills u->c_load from u->fz (the filters call it once per step: the
  /// prediction evaluates the model many times at the same loads).
  void Prepare(FilterInputs* u) const;
  /// Per-tire lateral force and slip angle, and their gradients in x.
  struct TireOutput {
    double fy, alpha;
    FVec dfy, dalpha;
  };
  std::array<TireOutput, kNumWheels> Tires(const FVec& x, const FilterInputs& u) const;
  /// |axle force state| / (linear force of its tires at their slip angles):
  /// about 1 in the linear range, falling as the tire nears its limit. 1 when
  /// the slip is too small to tell (below 0.005 rad on every tire).
  double SecantRatio(const FVec& x, const FilterInputs& u, bool front) const;
  /// The nominal tire's axle force at x (front or rear), for diagnostics and tests.
  double NominalAxleForce(const FVec& x, const FilterInputs& u, bool front) const;

  /// Bounds that keep the slow states physical.
  static constexpr double kMinScale = 0.4, kMaxScale = 2.5, kMinMu = 0.03, kMaxMu = 2.0;  // the project's friction range: a race car on a warm track reaches 1.7
  /// Largest biases the states may take: 3 deg/s of gyro, 1.5 m/s^2 of
  /// accelerometer (9 deg of tilt), 1 deg of road-wheel offset.
  static constexpr double kMaxGyroBias = 0.05, kMaxAccelBias = 1.5, kMaxSteerOffset = 0.0175;
  static_assert(kMinMu >= kMuMin && kMaxMu <= kMuMax, "the friction state lies in the project's friction range");

 private:
  template <typename T>
  T SlipAngle(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int wheel) const;
  template <typename T>
  T TanSlip(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int wheel) const;
  /// cos and sin of the road-wheel angle delta_m - bd.
  template <typename T>
  void Steer(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, T* c, T* s) const;
  template <typename T>
  T NominalTire(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u, int wheel) const;
  double CLoad(const FilterInputs& u, int wheel) const;
  template <typename T>
  Eigen::Matrix<T, fx::kN, 1> fT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const;
  template <typename T>
  Eigen::Matrix<T, fx::kM, 1> hT(const Eigen::Matrix<T, fx::kN, 1>& x, const FilterInputs& u) const;

  VehicleParams v_;
  TireModelOptions o_;
  bool brush_;
  std::array<double, kNumWheels> c_nominal_{}, fz_static_{};
};

}  // namespace mubench
