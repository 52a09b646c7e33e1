#pragma once
// Plausibility of an imported dataset's sign conventions (dataset-format.md:
// ISO 8855, positive slip angle gives negative lateral force). A column map
// with a sign wrong is the most common import mistake and shows in the data:
// for each pair below, the share of clearly excited samples (both magnitudes
// above a floor) whose signs contradict the convention. Above `max_share`
// over at least `min_samples` samples the pair is reported.
//   fy_W vs alpha_W      opposite signs expected (each wheel)
//   ay vs yaw_rate * vx  same sign expected (steady cornering: ay ~ r vx)
//   steer vs yaw_rate    same sign expected (forward driving, vx > 2 m/s)
#include <cstddef>
#include <string>
#include <vector>

#include "core/dataset.h"

namespace mubench {

struct SignCheckOptions {
  double max_share = 0.7;            ///< share of contradicting samples that is reported (1)
  std::size_t min_samples = 50;      ///< fewer excited samples: no verdict
  double alpha_floor_rad = 0.005;    ///< |alpha| above this counts as excited
  double fy_floor_share = 0.05;      ///< |fy| above this share of the column's max |fy|
  double accel_floor_mps2 = 0.5;     ///< |ay| and |yaw_rate vx| above this
  double steer_floor_rad = 0.005;    ///< |steer| above this (road-wheel angle)
  double yaw_floor_radps = 0.02;     ///< |yaw_rate| above this
};

/// One message per pair that contradicts its convention (empty when none).
std::vector<std::string> CheckSignConventions(const Dataset& ds, const SignCheckOptions& options = {});

}  // namespace mubench
