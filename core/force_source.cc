#include "core/force_source.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/error.h"
#include "core/sensor_sample.h"
#include "core/wheels.h"

namespace mubench {

std::vector<TireSample> TireSamplesFromColumns(const Dataset& ds, const std::string& prefix, int wheel) {
  const std::string w(kWheelNames[wheel]);
  for (const char* c : {"fy_", "fz_", "alpha_"})
    if (!ds.Has(prefix + c + w))
      throw InputError(fmt::format("dataset '{}': column '{}{}{}' is missing; force source '{}' needs it", ds.meta.name, prefix, c, w,
                                   prefix.empty() ? "measured" : "truth"));
  const auto& t = ds.Get("t");
  const auto& fy = ds.Get(prefix + "fy_" + w);
  const auto& fz = ds.Get(prefix + "fz_" + w);
  const auto& alpha = ds.Get(prefix + "alpha_" + w);
  const double c = ds.meta.vehicle.cornering_stiffness_n_per_rad(wheel);
  const std::vector<double>* fx = ds.Find(prefix + "fx_" + w);  // optional: the grip traction or braking takes
  std::vector<TireSample> out(ds.rows());
  for (std::size_t i = 0; i < ds.rows(); ++i) out[i] = {t[i], fy[i], fz[i], alpha[i], c, false, fx ? (*fx)[i] : 0.0};
  return out;
}

std::vector<TireStates> RunObserver(Observer& observer, const Dataset& ds, bool production_only) {
  observer.Reset(ds.meta.vehicle);
  const auto samples = SensorSamples(ds, production_only);
  std::vector<TireStates> out;
  out.reserve(samples.size());
  for (const auto& s : samples) out.push_back(observer.Update(s));
  return out;
}

std::vector<TireSample> TireSamplesFromStates(const Dataset& ds, const std::vector<TireStates>& states, int wheel) {
  const auto& t = ds.Get("t");
  const double c = ds.meta.vehicle.cornering_stiffness_n_per_rad(wheel);
  std::vector<TireSample> out(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const TireState& s = states[i].tires[wheel];
    out[i] = {t[i], s.fy_n, s.fz_n, s.alpha_rad, c, states[i].reinitialised, std::isfinite(s.fx_n) ? s.fx_n : 0.0};
  }
  return out;
}

std::vector<double> TrueMu(const Dataset& ds, int wheel) {
  const std::string col = "true_mu_" + std::string(kWheelNames[wheel]);
  if (const auto* mu = ds.Find(col)) return *mu;
  const auto& t = ds.Get("t");
  std::vector<double> out(ds.rows(), kNaN);
  for (const auto& seg : ds.meta.segments) {
    const auto first = std::lower_bound(t.begin(), t.end(), seg.start_s - 1e-9) - t.begin();
    const auto last = std::upper_bound(t.begin(), t.end(), seg.end_s + 1e-9) - t.begin();
    for (auto i = first; i < last; ++i) out[static_cast<std::size_t>(i)] = seg.mu;
  }
  return out;
}

}  // namespace mubench
