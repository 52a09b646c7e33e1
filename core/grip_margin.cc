#include "core/grip_margin.h"

#include <cmath>

#include <fmt/format.h>

#include "core/vehicle_params.h"
#include "core/wheels.h"

namespace mubench {

void GripOptions::Bind(OptionBinder& b) {
  b.Add("warn_share", &warn_share, "warn when the friction in use reaches this share of the known friction");
  b.Add("drive_share_front", &drive_share_front, "share of the traction force on the front axle where Fx comes from ax");
  b.Add("brake_share_front", &brake_share_front, "share of the braking force on the front axle where Fx comes from ax");
}

bool GripOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(warn_share > 0 && warn_share <= 1)) return fail(fmt::format("warn_share must be in (0, 1], found {}", warn_share));
  if (!(drive_share_front >= 0 && drive_share_front <= 1))
    return fail(fmt::format("drive_share_front must be in [0, 1], found {}", drive_share_front));
  if (!(brake_share_front >= 0 && brake_share_front <= 1))
    return fail(fmt::format("brake_share_front must be in [0, 1], found {}", brake_share_front));
  return true;
}

std::vector<double> GripFx(const Dataset& ds, int wheel, const std::vector<double>& source_fx, const GripOptions& o) {
  const std::vector<double>* column = ds.Find("fx_" + std::string(kWheelNames[wheel]));
  const std::vector<double>* ax = ds.Find("ax");
  const double m = ds.meta.vehicle.mass_kg;
  std::vector<double> fx(ds.rows(), kNaN);
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    if (i < source_fx.size() && std::isfinite(source_fx[i])) {
      fx[i] = source_fx[i];
    } else if (column && std::isfinite((*column)[i])) {
      fx[i] = (*column)[i];
    } else if (ax) {
      fx[i] = AxSplitFx(m, (*ax)[i], wheel, o);
    }
  }
  return fx;
}

double AxSplitFx(double mass_kg, double ax_mps2, int wheel, const GripOptions& o) {
  if (!std::isfinite(ax_mps2)) return kNaN;
  const double total = mass_kg * ax_mps2;
  const double share = total >= 0 ? o.drive_share_front : o.brake_share_front;
  return 0.5 * total * (wheel == kFL || wheel == kFR ? share : 1.0 - share);
}

std::optional<double> MuUsed(double fy_n, double fx_n, double fz_n) {
  if (!(fz_n > 0) || !std::isfinite(fz_n) || !std::isfinite(fy_n) || !std::isfinite(fx_n)) return std::nullopt;
  return std::hypot(fy_n, fx_n) / fz_n;
}

GripMargin GripMarginOf(const MuEstimate& e, const std::optional<double>& mu_used, double warn_share) {
  GripMargin g;
  g.mu_used = mu_used;
  if (mu_used && e.mu_lower && std::isfinite(*e.mu_lower)) {
    g.margin = *e.mu_lower - *mu_used;
    // A bound of 0 knows no grip: no warning can be judged against it.
    g.warning = *e.mu_lower > 0 && *mu_used >= warn_share * *e.mu_lower;
  }
  return g;
}

}  // namespace mubench
