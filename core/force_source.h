#pragma once
// Tire samples from a dataset's columns: `truth` reads true_fy/fz/alpha_*,
// `measured` the hub columns fy/fz/alpha_*. The nominal cornering stiffness
// comes from the dataset's vehicle (seed hypothesis 3).
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/mu_estimator.h"

namespace mubench {

/// Samples of one wheel from the columns PREFIXfy_W, PREFIXfz_W, PREFIXalpha_W
/// (prefix "true_" or ""). Throws InputError naming the missing column.
std::vector<TireSample> TireSamplesFromColumns(const Dataset& ds, const std::string& prefix, int wheel);

/// The true friction under a wheel per sample: true_mu_W when present, else
/// the segments' mu (NaN where unknown).
std::vector<double> TrueMu(const Dataset& ds, int wheel);

}  // namespace mubench
