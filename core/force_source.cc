#include "core/force_source.h"

#include "core/grip_margin.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/error.h"
#include "core/sensor_sample.h"
#include "core/stopwatch.h"
#include "core/wheels.h"

namespace mubench {

std::vector<double> GroundSpeed(const Dataset& ds) {
  const std::vector<double>* vx = ds.Find("vx");
  std::vector<double> out = vx ? *vx : std::vector<double>(ds.rows(), kNaN);
  const std::vector<double>* w[kNumWheels];
  for (int k = 0; k < kNumWheels; ++k)
    if (!(w[k] = ds.Find("omega_" + std::string(kWheelNames[k])))) return out;
  const double r = ds.meta.vehicle.wheel_radius_m;
  // The wheel speeds where vx is absent or empty.
  for (std::size_t i = 0; i < ds.rows(); ++i)
    if (std::isnan(out[i])) out[i] = 0.25 * r * ((*w[0])[i] + (*w[1])[i] + (*w[2])[i] + (*w[3])[i]);
  return out;
}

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
  const std::vector<double>* mz = ds.Find(prefix + "mz_" + w);
  const std::vector<double>* kappa = ds.Find(prefix + "kappa_" + w);
  // The column torque is a sensor (there is no noise-free column of it); it
  // goes with either force source, as the observers pass it on.
  const std::vector<double>* torque = IsFront(wheel) ? ds.Find("steer_torque") : nullptr;
  const std::string pw(kWheelNames[wheel == kFL ? kFR : kFL]);
  const std::vector<double>*pfy = ds.Find(prefix + "fy_" + pw), *pfz = ds.Find(prefix + "fz_" + pw), *palpha = ds.Find(prefix + "alpha_" + pw);
  if (!pfy || !pfz || !palpha) torque = nullptr;
  const std::vector<double> rate = torque ? SteerRate(ds) : std::vector<double>{};
  const std::vector<double> speed = GroundSpeed(ds);
  std::vector<TireSample> out(ds.rows());
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    out[i] = {t[i], fy[i], fz[i], alpha[i], c, false, fx ? (*fx)[i] : 0.0};
    out[i].speed_mps = speed[i];
    out[i].nominal_load_n = ds.meta.vehicle.static_load_n(wheel);
    if (mz) out[i].mz_nm = (*mz)[i];
    if (kappa) out[i].kappa = (*kappa)[i];
    if (torque) {
      out[i].axle_mz_nm = AxleAligningMoment(ds.meta.vehicle, (*torque)[i], fy[i] + (*pfy)[i]);
      out[i].partner_fy_n = (*pfy)[i];
      out[i].partner_fz_n = (*pfz)[i];
      out[i].partner_alpha_rad = (*palpha)[i];
      if (i < rate.size()) out[i].steer_rate_rad_s = rate[i];
    }
  }
  return out;
}

std::vector<double> SteerRate(const Dataset& ds) {
  const std::vector<double>* steer = ds.Find("steer");
  const std::vector<double>& t = ds.Get("t");
  std::vector<double> out(ds.rows(), kNaN);
  if (!steer) return out;
  const std::size_t n = ds.rows(), h = 10;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= h ? i - h : 0, b = std::min(n - 1, i + h);
    const double dt = t[b] - t[a];
    if (dt > 0) out[i] = ((*steer)[b] - (*steer)[a]) / dt;
  }
  return out;
}

double AxleAligningMoment(const VehicleParams& v, double steer_torque_nm, double front_fy_n) {
  return -v.steering_ratio * (1.0 + v.steering_assist_gain) * steer_torque_nm + v.mechanical_trail_m * front_fy_n;
}

std::vector<TireStates> RunObserver(Observer& observer, const Dataset& ds, bool production_only) {
  return RunObserver(observer, ds.meta.vehicle, SensorSamples(ds, production_only));
}

std::vector<TireStates> RunObserver(Observer& observer, const VehicleParams& vehicle, const std::vector<SensorSample>& samples,
                                    ObserverTime* time) {
  observer.Reset(vehicle);
  std::vector<TireStates> out(samples.size());
  if (!time) {
    for (std::size_t i = 0; i < samples.size(); ++i) out[i] = observer.Update(samples[i]);
    return out;
  }
  // Timed in blocks whose outputs stay in cache (1024 states, about 0.5 MB):
  // storing them for the estimators is the harness's work, not observing,
  // and moving ~0.5 kB per sample to memory costs about what a column copy
  // does. Two reads of each clock per block.
  constexpr std::size_t kBlock = 1024;
  std::vector<TireStates> block(std::min(kBlock, samples.size()));
  *time = {};
  for (std::size_t i0 = 0; i0 < samples.size(); i0 += kBlock) {
    const std::size_t m = std::min(kBlock, samples.size() - i0);
    const Stopwatch sw;
    for (std::size_t k = 0; k < m; ++k) block[k] = observer.Update(samples[i0 + k]);
    time->wall_ns += sw.WallNs();
    time->cpu_ns += sw.CpuNs();
    std::move(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(m), out.begin() + static_cast<std::ptrdiff_t>(i0));
  }
  return out;
}

std::vector<TireSample> TireSamplesFromStates(const Dataset& ds, const std::vector<TireStates>& states, int wheel) {
  const auto& t = ds.Get("t");
  const VehicleParams& v = ds.meta.vehicle;
  const double c = v.cornering_stiffness_n_per_rad(wheel);
  const std::vector<double> rate = IsFront(wheel) ? SteerRate(ds) : std::vector<double>{};
  const std::vector<double> speed = GroundSpeed(ds);
  // Where the source has no longitudinal force (the observers), the grip
  // braking or traction takes comes from the dataset's fx_* column or m ax
  // split by the default drive and brake shares (core/grip_margin.h): what
  // the tire uses is the combined force, and the car's accelerometers say so.
  std::vector<double> source_fx(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) source_fx[i] = states[i].tires[wheel].fx_n;
  const std::vector<double> fx = GripFx(ds, wheel, source_fx, GripOptions{});
  std::vector<TireSample> out(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const TireState& s = states[i].tires[wheel];
    TireSample& o = out[i];
    o.t_s = t[i];
    o.speed_mps = i < speed.size() ? speed[i] : kNaN;
    o.fy_n = s.fy_n;
    o.fz_n = s.fz_n;
    o.alpha_rad = s.alpha_rad;
    o.c_alpha_n_per_rad = c;
    o.nominal_load_n = v.static_load_n(wheel);
    o.discontinuity = states[i].reinitialised;
    o.fx_n = std::isfinite(fx[i]) ? fx[i] : 0.0;
    o.mz_nm = s.mz_nm;
    o.kappa = s.kappa;
    o.var_fy_n2 = s.var_fy;
    o.var_fz_n2 = s.var_fz;
    o.var_alpha_rad2 = s.var_alpha;
    if (IsFront(wheel) && std::isfinite(states[i].steer_torque)) {
      const TireState& p = states[i].tires[wheel == kFL ? kFR : kFL];
      o.axle_mz_nm = AxleAligningMoment(v, states[i].steer_torque, s.fy_n + p.fy_n);
      o.partner_fy_n = p.fy_n;
      o.partner_fz_n = p.fz_n;
      o.partner_alpha_rad = p.alpha_rad;
      if (i < rate.size()) o.steer_rate_rad_s = rate[i];
    }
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
