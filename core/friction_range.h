#pragma once
// The one friction range of the project: every mu_max it reads, writes,
// estimates or scores lies in [kMuMin, kMuMax]. Dry asphalt peaks near 1.2,
// racing tires on a warm track near 1.7; nothing a road car meets passes 2.
// The dataset reader rejects a `true_mu_*` cell or a segment's `mu` outside it
// (docs/dataset-format.md), the score's prior is the whole range
// (docs/metrics.md), and every estimator's range lies inside it.
#include <algorithm>

namespace mubench {

inline constexpr double kMuMin = 0.0;
inline constexpr double kMuMax = 2.0;

/// `mu` clipped to the friction range (NaN stays NaN).
inline double ClipToFrictionRange(double mu) { return mu != mu ? mu : std::clamp(mu, kMuMin, kMuMax); }

/// Whether `mu` is a friction value of the range (false for NaN).
inline bool InFrictionRange(double mu) { return mu >= kMuMin && mu <= kMuMax; }

}  // namespace mubench
