#pragma once
// One dataset row as observers see it. Filters read only the sensor fields;
// the trivial observers `truth` and `measured` read the tire-level columns, so
// the harness has one code path. Absent values are NaN.
#include <array>
#include <vector>

#include "core/dataset.h"
#include "core/wheels.h"

namespace mubench {

struct SensorSample {
  double t = 0, ax = kNaN, ay = kNaN, yaw_rate = kNaN, steer = kNaN;
  double vx = kNaN;  ///< from the vx column, else the mean wheel speed x R
  std::array<double, kNumWheels> omega{kNaN, kNaN, kNaN, kNaN};
  double roll_rate = kNaN;
  std::array<double, kNumWheels> defl{kNaN, kNaN, kNaN, kNaN};
  // Tire-level and truth columns (for the trivial observers and for scoring only).
  std::array<double, kNumWheels> fy{kNaN, kNaN, kNaN, kNaN}, fz{kNaN, kNaN, kNaN, kNaN}, alpha{kNaN, kNaN, kNaN, kNaN};
  std::array<double, kNumWheels> fx{kNaN, kNaN, kNaN, kNaN}, true_fx{kNaN, kNaN, kNaN, kNaN};
  std::array<double, kNumWheels> true_fy{kNaN, kNaN, kNaN, kNaN}, true_fz{kNaN, kNaN, kNaN, kNaN},
      true_alpha{kNaN, kNaN, kNaN, kNaN};
  std::array<double, kNumWheels> mz{kNaN, kNaN, kNaN, kNaN}, true_mz{kNaN, kNaN, kNaN, kNaN};
  std::array<double, kNumWheels> kappa{kNaN, kNaN, kNaN, kNaN}, true_kappa{kNaN, kNaN, kNaN, kNaN};
  double steer_torque = kNaN;  ///< N m at the steering column (EPS torsion bar)
};

struct SensorSet {
  bool roll_rate = false;    ///< the dataset has roll_rate
  bool deflections = false;  ///< the dataset has all four defl_*
  bool vx = false;           ///< vx column (else wheel speeds)
};

/// Every row of a dataset. `production_only` drops roll rate and deflections, so
/// an observer runs on ax, ay, yaw_rate, steer and vx (or wheel speeds) alone.
std::vector<SensorSample> SensorSamples(const Dataset& ds, bool production_only = false, SensorSet* present = nullptr);

}  // namespace mubench
