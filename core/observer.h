#pragma once
// The interface of the observers that turn sensors into per-tire forces, loads
// and slip angles (DESIGN.md; Doumiati et al. 2009).
#include <array>
#include <string>

#include "core/sensor_sample.h"
#include "core/vehicle_params.h"

namespace mubench {

struct TireState {
  double fy_n = kNaN, fz_n = kNaN, alpha_rad = kNaN;
  double fx_n = kNaN;  ///< longitudinal force where the source has it (NaN: unknown)
  double mz_nm = kNaN;  ///< aligning moment where the source has it (NaN: unknown)
  double kappa = kNaN;  ///< longitudinal slip ratio where the source has it (NaN: unknown)
  double var_fy = kNaN, var_fz = kNaN, var_alpha = kNaN;  ///< variances (N^2, N^2, rad^2)
};

struct TireStates {
  std::array<TireState, kNumWheels> tires;
  double vx = kNaN, beta = kNaN;          ///< m/s, rad (sideslip at the cg)
  double var_vx = kNaN, var_beta = kNaN;
  double vy = kNaN, r = kNaN;             ///< lateral speed at the cg (m/s), yaw rate (rad/s)
  double steer_torque = kNaN;             ///< the steering-column torque the source passes on (N m; NaN: none)
  /// Covariance of [vx, vy, r], row-major (NaN when the observer has none).
  std::array<double, 9> cov_body{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  bool ok = true;                          ///< false: numerical trouble this step (see message)
  /// The observer started afresh at this step (numerical trouble, or its
  /// consistency monitor found it out of its bounds): what came before is not
  /// continuous with what follows, and estimators fed by it drop older samples.
  bool reinitialised = false;
  std::string message;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void Reset(const VehicleParams& vehicle) = 0;
  virtual TireStates Update(const SensorSample& s) = 0;
};

}  // namespace mubench
