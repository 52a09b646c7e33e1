#pragma once
// Tire samples from a dataset's columns: `truth` reads true_fy/fz/alpha_*,
// `measured` the hub columns fy/fz/alpha_*. The nominal cornering stiffness
// comes from the dataset's vehicle (seed hypothesis 3).
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/mu_estimator.h"
#include "core/observer.h"

namespace mubench {

/// Samples of one wheel from the columns PREFIXfy_W, PREFIXfz_W, PREFIXalpha_W
/// (prefix "true_" or ""). Throws InputError naming the missing column.
std::vector<TireSample> TireSamplesFromColumns(const Dataset& ds, const std::string& prefix, int wheel);

/// Runs an observer over every row of a dataset (reset with its vehicle first).
std::vector<TireStates> RunObserver(Observer& observer, const Dataset& ds, bool production_only = false);

/// What an observer's Update calls cost over a run (ns), wall and thread CPU
/// clock (core/stopwatch.h); building the samples is not part of it.
struct ObserverTime {
  double wall_ns = 0, cpu_ns = 0;
};
/// Runs an observer over samples built beforehand (SensorSamples), reset with
/// `vehicle` first; with `time`, times the Update calls alone.
std::vector<TireStates> RunObserver(Observer& observer, const VehicleParams& vehicle, const std::vector<SensorSample>& samples,
                                    ObserverTime* time = nullptr);

/// The front tires' summed aligning moment (N m) that a steering-column
/// torque implies: -i (1 + A) T + n_mech (Fy_fl + Fy_fr), the vehicle's
/// steering_ratio, steering_assist_gain and mechanical_trail_m (the column
/// friction of datasets/steering.h is left in as noise).
double AxleAligningMoment(const VehicleParams& v, double steer_torque_nm, double front_fy_n);

/// The road-wheel steering rate (rad/s): the `steer` column's slope over
/// +-10 samples (NaN everywhere without the column).
std::vector<double> SteerRate(const Dataset& ds);
/// The speed over ground a car's sensors give, per row: the `vx` column, else
/// the mean wheel speed x R; NaN where neither is there.
std::vector<double> GroundSpeed(const Dataset& ds);

/// Samples of one wheel from an observer's output: forces, load, slip angle,
/// and where the source has them the moment, the slip ratio and (front
/// tires) the front axle's moment from the steering column. Where the
/// source has no longitudinal force, fx_n is the dataset's fx_* column or
/// m ax split by the default shares (core/grip_margin.h, GripFx).
std::vector<TireSample> TireSamplesFromStates(const Dataset& ds, const std::vector<TireStates>& states, int wheel);

/// The true friction under a wheel per sample: true_mu_W when present, else
/// the segments' mu (NaN where unknown).
std::vector<double> TrueMu(const Dataset& ds, int wheel);

}  // namespace mubench
