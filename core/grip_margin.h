#pragma once
// The grip-margin indicator (docs/metrics.md, "Grip margin"): per wheel the
// friction in use, mu_used = sqrt(Fx^2 + Fy^2) / Fz, against the friction known
// to be available, mu_lower (the estimate's interval's lower end, or its
// bound): margin = mu_lower - mu_used, and a warning when mu_used reaches
// warn_share of mu_lower. The quantity a driver warning needs: how much of
// the grip that is known to be there is already spent.
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/mu_estimator.h"
#include "core/options.h"

namespace mubench {

struct GripOptions {
  double warn_share = 0.8;          ///< warn when mu_used >= warn_share mu_lower (1)
  /// Where neither the force source nor the dataset gives Fx, it is m ax split
  /// over the wheels: traction by drive_share_front to the front axle (1:
  /// front-wheel drive), braking by brake_share_front, half to each side.
  double drive_share_front = 1.0;   ///< of the traction force (1)
  double brake_share_front = 0.65;  ///< of the braking force (1)

  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// The longitudinal force of one wheel per sample for the friction in use:
/// `source_fx[i]` where given and finite (the force source's own), else the
/// dataset's `fx_<wheel>` column where finite, else mass x ax split by the
/// options. Every entry is finite where ax is.
std::vector<double> GripFx(const Dataset& ds, int wheel, const std::vector<double>& source_fx, const GripOptions& options);

/// One wheel's share of the longitudinal force m ax: half of the axle's,
/// the front axle taking drive_share_front of traction and brake_share_front
/// of braking (NaN where ax is not finite).
double AxSplitFx(double mass_kg, double ax_mps2, int wheel, const GripOptions& options);

/// sqrt(Fx^2 + Fy^2) / Fz, or empty where Fz is not positive or a force is not finite.
std::optional<double> MuUsed(double fy_n, double fx_n, double fz_n);

struct GripMargin {
  std::optional<double> mu_used, margin;  ///< margin = mu_lower - mu_used, where both are known
  bool warning = false;                   ///< mu_used >= warn_share mu_lower (and mu_lower > 0)
};

/// The indicator for one estimate and the friction in use.
GripMargin GripMarginOf(const MuEstimate& e, const std::optional<double>& mu_used, double warn_share);

}  // namespace mubench
