#include "datasets/simulator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/rng.h"
#include "core/tire_presets.h"
#include "datasets/scenario.h"
#include "datasets/steering.h"
#include "datasets/vehicle_presets.h"

namespace mubench {

namespace {

// 10^-8 ... 10^14 (kDecades[i] = 10^(i - 8)).
constexpr double kDecades[] = {1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3,
                               1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14};

// Values are kept to 9 significant digits: far below any sensor's resolution,
// and what is in memory is exactly what the file holds. n / 10^k with both
// exact is the double nearest to that decimal, so the writer's shortest form
// is the 9-digit decimal itself.
double Round9(double v) {
  if (!std::isfinite(v) || v == 0.0) return v;
  static const double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
                                  1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  // floor(log10|v|), by comparison with the powers of ten where |v| is clearly
  // between two of them (the usual case: a few comparisons instead of a
  // logarithm), by the logarithm itself near a power of ten, where rounding
  // decides (so the result is always the logarithm's, bit for bit).
  const double a = std::abs(v);
  int e;
  if (a >= 1e-7 && a < 1e14) {
    // From the binary exponent: floor(e2 log10 2) is floor(log10 a) or one less.
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int e2 = static_cast<int>(bits >> 52) - 1023;
    e = (e2 * 78913) >> 18;  // floor(e2 log10 2) for |e2| < 2^10
    if (a >= kDecades[e + 9]) ++e;  // now kDecades[e + 8] = 10^e <= a
    const double lo = kDecades[e + 8], hi = kDecades[e + 9];
    if (a < lo * (1.0 + 1e-12) || a > hi * (1.0 - 1e-12)) e = static_cast<int>(std::floor(std::log10(a)));
  } else {
    e = static_cast<int>(std::floor(std::log10(a)));
  }
  const int k = 8 - e;
  if (k >= 0 && k <= 22) return std::nearbyint(v * kPow10[k]) / kPow10[k];
  if (k < 0 && k >= -22) return std::nearbyint(v / kPow10[-k]) * kPow10[-k];
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  double out = v;
  std::from_chars(buf, r.ptr, out);
  return out;
}

std::string W(const char* prefix, int w) { return std::string(prefix) + std::string(kWheelNames[w]); }

// Column indices of the simulator's output, in writing order.
struct Columns {
  std::size_t t, ax, ay, yaw_rate, steer, vx, roll_rate;
  std::size_t omega[4], defl[4], fy[4], fz[4], alpha[4];
  std::size_t true_mu[4], true_fx[4], true_fy[4], true_fz[4], true_alpha[4], true_kappa[4];
  std::size_t true_vx, true_vy, true_beta, true_roll, true_yaw_rate;
  // After the columns above (so that those keep their places): the signals of
  // the longitudinal slip and the aligning moment. The moment's columns only
  // for a tire that has one.
  bool moments;
  std::size_t steer_torque = 0;
  std::size_t fx[4], kappa[4], mz[4] = {}, true_mz[4] = {};

  Columns(Dataset& ds, bool with_moments) : moments(with_moments) {
    t = ds.AddEmptyColumn("t");
    ax = ds.AddEmptyColumn("ax");
    ay = ds.AddEmptyColumn("ay");
    yaw_rate = ds.AddEmptyColumn("yaw_rate");
    steer = ds.AddEmptyColumn("steer");
    vx = ds.AddEmptyColumn("vx");
    for (int w = 0; w < 4; ++w) omega[w] = ds.AddEmptyColumn(W("omega_", w));
    roll_rate = ds.AddEmptyColumn("roll_rate");
    for (int w = 0; w < 4; ++w) defl[w] = ds.AddEmptyColumn(W("defl_", w));
    for (int w = 0; w < 4; ++w) fy[w] = ds.AddEmptyColumn(W("fy_", w));
    for (int w = 0; w < 4; ++w) fz[w] = ds.AddEmptyColumn(W("fz_", w));
    for (int w = 0; w < 4; ++w) alpha[w] = ds.AddEmptyColumn(W("alpha_", w));
    for (int w = 0; w < 4; ++w) true_mu[w] = ds.AddEmptyColumn(W("true_mu_", w));
    for (int w = 0; w < 4; ++w) true_fx[w] = ds.AddEmptyColumn(W("true_fx_", w));
    for (int w = 0; w < 4; ++w) true_fy[w] = ds.AddEmptyColumn(W("true_fy_", w));
    for (int w = 0; w < 4; ++w) true_fz[w] = ds.AddEmptyColumn(W("true_fz_", w));
    for (int w = 0; w < 4; ++w) true_alpha[w] = ds.AddEmptyColumn(W("true_alpha_", w));
    for (int w = 0; w < 4; ++w) true_kappa[w] = ds.AddEmptyColumn(W("true_kappa_", w));
    true_vx = ds.AddEmptyColumn("true_vx");
    true_vy = ds.AddEmptyColumn("true_vy");
    true_beta = ds.AddEmptyColumn("true_beta");
    true_roll = ds.AddEmptyColumn("true_roll");
    true_yaw_rate = ds.AddEmptyColumn("true_yaw_rate");
    if (moments) steer_torque = ds.AddEmptyColumn("steer_torque");
    for (int w = 0; w < 4; ++w) fx[w] = ds.AddEmptyColumn(W("fx_", w));
    for (int w = 0; w < 4; ++w) kappa[w] = ds.AddEmptyColumn(W("kappa_", w));
    if (moments) {
      for (int w = 0; w < 4; ++w) mz[w] = ds.AddEmptyColumn(W("mz_", w));
      for (int w = 0; w < 4; ++w) true_mz[w] = ds.AddEmptyColumn(W("true_mz_", w));
    }
  }
};

class Recorder {
 public:
  // `rng` draws the noise of the columns that existed before the longitudinal
  // and moment signals, `rng_extra` that of those (so the former's draws, and
  // values, are what they were).
  Recorder(Dataset& ds, const SensorOptions& sensors, bool noise, Rng& rng, Rng& rng_extra, double rate_hz, bool moments,
           const VehicleParams& vehicle, const SteeringSystem& steering)
      : ds_(ds), cols_(ds, moments), sensors_(sensors), noise_(noise), rng_(rng), rng_extra_(rng_extra), dt_(1.0 / rate_hz),
        vehicle_(vehicle), steering_(steering) {}

  /// Makes room for `n` more rows (no reallocation while recording a run).
  /// Capacity grows at least twofold: reserving exactly per run copied every
  /// column once per run, quadratic in the runs of a long --concat.
  void Reserve(std::size_t n) {
    for (std::size_t c = 0; c < ds_.num_columns(); ++c) {
      auto& col = ds_.mutable_column(c);
      const std::size_t need = col.size() + n;
      if (col.capacity() < need) col.reserve(std::max(need, 2 * col.capacity()));
    }
  }

  void Record(double t, const VehicleState& s, const Controls& u, const VehicleOutputs& o) {
    Put(cols_.t, t);
    Put(cols_.ax, Measure(cols_.ax, o.ax, sensors_.ax));
    // The accelerometer rolls with the body and so senses g sin(roll).
    Put(cols_.ay, Measure(cols_.ay, o.ay + kGravity * std::sin(s.phi), sensors_.ay));
    Put(cols_.yaw_rate, Measure(cols_.yaw_rate, s.r, sensors_.yaw_rate));
    Put(cols_.steer, Measure(cols_.steer, u.steer_rad, sensors_.steer));
    Put(cols_.vx, Measure(cols_.vx, s.vx, sensors_.vx));
    for (int w = 0; w < 4; ++w) Put(cols_.omega[w], Measure(cols_.omega[w], s.omega[w], sensors_.omega));
    Put(cols_.roll_rate, Measure(cols_.roll_rate, s.phi_dot, sensors_.roll_rate));
    for (int w = 0; w < 4; ++w) Put(cols_.defl[w], Measure(cols_.defl[w], o.deflection_m[w], sensors_.defl));
    for (int w = 0; w < 4; ++w) Put(cols_.fy[w], Measure(cols_.fy[w], o.fy[w], sensors_.fy));
    for (int w = 0; w < 4; ++w) Put(cols_.fz[w], std::max(Measure(cols_.fz[w], o.fz[w], sensors_.fz), 1.0));
    for (int w = 0; w < 4; ++w) Put(cols_.alpha[w], Measure(cols_.alpha[w], o.alpha[w], sensors_.alpha));
    for (int w = 0; w < 4; ++w) Put(cols_.true_mu[w], o.peak_mu[w]);
    for (int w = 0; w < 4; ++w) Put(cols_.true_fx[w], o.fx[w]);
    for (int w = 0; w < 4; ++w) Put(cols_.true_fy[w], o.fy[w]);
    // A lifted wheel is written with a 1 N load: the format requires fz > 0.
    for (int w = 0; w < 4; ++w) Put(cols_.true_fz[w], std::max(o.fz[w], 1.0));
    for (int w = 0; w < 4; ++w) Put(cols_.true_alpha[w], o.alpha[w]);
    for (int w = 0; w < 4; ++w) Put(cols_.true_kappa[w], o.kappa[w]);
    Put(cols_.true_vx, s.vx);
    Put(cols_.true_vy, s.vy);
    Put(cols_.true_beta, std::atan2(s.vy, s.vx));
    Put(cols_.true_roll, s.phi);
    Put(cols_.true_yaw_rate, s.r);
    if (cols_.moments) {
      const double torque = SteerColumnTorque(steering_, vehicle_.steering_ratio, vehicle_.mechanical_trail_m, o.mz[kFL], o.mz[kFR],
                                              o.fy[kFL], o.fy[kFR], u.steer_rate_rad_s);
      Put(cols_.steer_torque, Measure(cols_.steer_torque, torque, sensors_.steer_torque, rng_extra_));
    }
    for (int w = 0; w < 4; ++w) Put(cols_.fx[w], Measure(cols_.fx[w], o.fx[w], sensors_.fx, rng_extra_));
    for (int w = 0; w < 4; ++w) Put(cols_.kappa[w], Measure(cols_.kappa[w], o.kappa[w], sensors_.kappa, rng_extra_));
    if (cols_.moments) {
      for (int w = 0; w < 4; ++w) Put(cols_.mz[w], Measure(cols_.mz[w], o.mz[w], sensors_.mz, rng_extra_));
      for (int w = 0; w < 4; ++w) Put(cols_.true_mz[w], o.mz[w]);
    }
  }

 private:
  double Measure(std::size_t col, double truth, const SensorNoise& n) { return Measure(col, truth, n, rng_); }
  double Measure(std::size_t col, double truth, const SensorNoise& n, Rng& rng) {
    if (!noise_) return truth;
    double drift = 0.0;
    if (n.drift > 0.0) {
      // First-order Gauss-Markov bias, exact over one sample. Drawn only for
      // drifting sensors, so the default profile's draws are unchanged.
      if (drift_.size() <= col) drift_.resize(col + 1, 0.0);
      const double phi = std::exp(-dt_ / n.drift_tau_s);
      drift_[col] = phi * drift_[col] + n.drift * std::sqrt(1.0 - phi * phi) * rng.Gaussian();
      drift = drift_[col];
    }
    return truth + n.bias + drift + n.sigma * rng.Gaussian();
  }
  void Put(std::size_t c, double v) { ds_.mutable_column(c).push_back(Round9(v)); }

  Dataset& ds_;
  Columns cols_;
  const SensorOptions& sensors_;
  bool noise_;
  Rng& rng_;
  Rng& rng_extra_;
  double dt_;
  const VehicleParams& vehicle_;
  const SteeringSystem& steering_;
  std::vector<double> drift_;
};

struct RunInfo {
  std::vector<std::size_t> crossing_samples;  // first sample at or past each stretch start
};

// Drives the scenario for its duration, or until the cg's odometer reaches
// `stop_m` (the sample at or past it is not recorded).
RunInfo RunOnce(const SimulationConfig& cfg, const Scenario& sc, const Road& road, const TireModel& tf,
                const TireModel& tr, std::size_t sample_offset, int substeps, Recorder& rec,
                double stop_m = std::numeric_limits<double>::infinity()) {
  const double rate = cfg.rate_hz;
  const double dt = 1.0 / (rate * substeps);
  VehicleModel model(cfg.vehicle, cfg.chassis, tf, tr, road);
  DriverOptions driver_options = cfg.driver;
  driver_options.max_accel_mps2 = std::max(driver_options.max_accel_mps2, sc.min_accel_limit_mps2);
  driver_options.max_decel_mps2 = std::max(driver_options.max_decel_mps2, sc.min_decel_limit_mps2);
  driver_options.slip_control_per_wheel = driver_options.slip_control_per_wheel || sc.wheel_slip_control;
  if (sc.slip_target > 0.0) driver_options.slip_control_threshold = sc.slip_target - 0.5 * driver_options.slip_control_band;
  Driver driver(driver_options, cfg.vehicle, cfg.chassis, sc.path, sc.speed_ref_mps, sc.open_loop_steer_rad);
  if (sc.accel_demand_mps2) driver.SetAccelerationDemand(sc.accel_demand_mps2);
  VehicleState s;
  s.vx = sc.initial_speed_mps;
  for (auto& w : s.omega) w = s.vx / cfg.vehicle.wheel_radius_m;
  const auto n = static_cast<std::size_t>(std::llround(sc.duration_s * rate));
  rec.Reserve(n);
  RunInfo info;
  const auto& stretches = road.stretches();
  std::size_t next_stretch = 1;
  std::size_t recorded = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double t_local = static_cast<double>(i) / rate;
    if (s.distance_m >= stop_m) {
      recorded = i;
      break;
    }
    while (next_stretch < stretches.size() && s.distance_m >= stretches[next_stretch].start_m) {
      info.crossing_samples.push_back(i);
      ++next_stretch;
    }
    Controls u = driver.Update(s, t_local, dt);
    // The sample is the state before the step; its outputs come from the
    // step's first stage (the same numbers as model.Evaluate(s, u)).
    const VehicleState at_sample = s;
    VehicleOutputs o;
    model.Step(s, u, dt, &o);
    rec.Record(static_cast<double>(sample_offset + i) / rate, at_sample, u, o);
    for (int j = 1; j < substeps; ++j) {
      u = driver.Update(s, t_local + j * dt, dt);
      model.Step(s, u, dt);
    }
    if (!std::isfinite(s.vx) || !std::isfinite(s.vy) || !std::isfinite(s.r) || !std::isfinite(s.phi))
      throw InputError(fmt::format("simulation of '{}' became non-finite at t = {} s: the drive asked for cannot be driven "
                                   "(check its speed, acceleration and path parameters, docs/simulator.md \"Parameter limits\")",
                                   sc.name, t_local));
  }
  while (info.crossing_samples.size() + 1 < stretches.size()) info.crossing_samples.push_back(recorded);
  return info;
}

}  // namespace

const std::vector<std::string>& VehicleMismatch::Keys() {
  static const std::vector<std::string> keys = {"mass", "cornering_stiffness", "cg_position"};
  return keys;
}

void VehicleMismatch::Set(const std::string& key, double value, const std::string& where) {
  if (!std::isfinite(value) || value <= -0.9 || value >= 10.0)
    throw InputError(fmt::format("{}: vehicle_mismatch.{}: expected a relative change in (-0.9, 10), found {}", where, key, value));
  if (key == "mass") mass = value;
  else if (key == "cornering_stiffness") cornering_stiffness = value;
  else if (key == "cg_position") cg_position = value;
  else throw InputError(fmt::format("{}: unknown vehicle_mismatch key '{}'; valid: mass, cornering_stiffness, cg_position", where, key));
}

TireParams AxleTireParams(const SimulationConfig& cfg, bool front) {
  TireParams p = cfg.tire;
  p.cornering_stiffness_n_per_rad =
      front ? cfg.vehicle.cornering_stiffness_front_n_per_rad : cfg.vehicle.cornering_stiffness_rear_n_per_rad;
  p.nominal_load_n = cfg.vehicle.static_load_n(front ? kFL : kRL);
  const bool real_tire = cfg.tire_model == "magic_formula" || cfg.tire_model == "tmeasy";
  p.load_sensitivity_p = cfg.load_sensitivity_p.value_or(real_tire ? cfg.tire.load_sensitivity_p : 0.0);
  return p;
}

void SelectTire(SimulationConfig& cfg, const std::string& name, const std::string& where) {
  const bool preset = ApplyTireChoice(name, &cfg.tire_model, &cfg.tire, where);
  cfg.tire_preset = preset ? name : "";
}

void SelectVehicle(SimulationConfig& cfg, const std::string& name, const std::string& where) {
  const VehiclePreset& p = GetVehiclePreset(name, where);
  cfg.vehicle = p.vehicle;
  cfg.chassis = p.chassis;
  cfg.vehicle_preset = p.name;
}

namespace {

void CheckSamples(double samples) {
  if (!(samples >= kMinSamples))
    throw InputError(fmt::format("simulation: {:.3g} samples asked for (duration x rate); a dataset needs at least {} (raise --rate or duration_s)",
                                 samples, kMinSamples));
  if (samples > kMaxSamples)
    throw InputError(fmt::format("simulation: {:.3g} samples asked for (duration x rate); the limit is {:g} (docs/simulator.md)", samples,
                                 kMaxSamples));
}

// The vehicle description the dataset carries: the simulated car's, off by
// the configured mismatch, with the EPS gain that made steer_torque.
VehicleParams WrittenVehicle(const SimulationConfig& cfg) {
  VehicleParams wv = cfg.vehicle;
  wv.defaulted_keys.clear();
  wv.steering_assist_gain = cfg.steering.assist_gain;
  const VehicleMismatch& mm = cfg.vehicle_mismatch;
  const double L = wv.wheelbase_m();
  wv.mass_kg *= 1.0 + mm.mass;
  wv.cornering_stiffness_front_n_per_rad *= 1.0 + mm.cornering_stiffness;
  wv.cornering_stiffness_rear_n_per_rad *= 1.0 + mm.cornering_stiffness;
  wv.cg_to_front_axle_m *= 1.0 + mm.cg_position;
  wv.cg_to_rear_axle_m = L - wv.cg_to_front_axle_m;
  std::string err;
  if (!wv.IsValid(&err)) throw InputError("vehicle_mismatch: the written vehicle is not valid: " + err);
  return wv;
}

// Samples of a concatenation: each road's run with its own parameters.
double ConcatSamples(const SimulationConfig& cfg) {
  double total = 0;
  for (std::size_t i = 0; i < cfg.roads.size(); ++i) {
    std::map<std::string, double> params = cfg.scenario_params;
    if (!cfg.road_params.empty())
      for (const auto& [k, v] : cfg.road_params[i]) params[k] = v;
    total += BuildScenario(cfg.scenario, params, 1).duration_s * cfg.rate_hz;
  }
  return total;
}

// The checks that need no simulation (CheckSimulation and Simulate share them).
void CheckConfig(const SimulationConfig& cfg) {
  if (!(cfg.rate_hz > 0.0) || !(cfg.rate_hz <= kMaxRateHz))
    throw InputError(fmt::format("rate: expected a sample rate in (0, {}] Hz, found {}", kMaxRateHz, cfg.rate_hz));
  if (!(cfg.min_internal_rate_hz > 0.0) || !(cfg.min_internal_rate_hz <= kMaxInternalRateHz))
    throw InputError(fmt::format("internal rate: expected (0, {}] Hz, found {}", kMaxInternalRateHz, cfg.min_internal_rate_hz));
  // The integrator's steps per output sample (an int in Simulate).
  if (!(cfg.min_internal_rate_hz / cfg.rate_hz <= kMaxSubsteps))
    throw InputError(fmt::format("rate: {} Hz is more than {} integrator steps ({} Hz) per sample; expected at least {} Hz", cfg.rate_hz,
                                 kMaxSubsteps, cfg.min_internal_rate_hz, cfg.min_internal_rate_hz / kMaxSubsteps));
  if (cfg.roads.empty()) throw InputError("road: expected at least one road");
  if (cfg.mode == RoadMode::kSingle && cfg.roads.size() > 1)
    throw InputError(fmt::format("road: {} roads given; several roads need --concat or --continuous", cfg.roads.size()));
  if (!cfg.mu_right.empty() && cfg.mu_right.size() != cfg.roads.size())
    throw InputError("road: mu_right must give one value per road");
  if (!cfg.road_params.empty() && (cfg.road_params.size() != cfg.roads.size() || cfg.mode != RoadMode::kConcat))
    throw InputError(fmt::format("params: per-road values need --concat and one value per road ({} roads, {} values)",
                                 cfg.roads.size(), cfg.road_params.size()));
  std::string err;
  if (!cfg.vehicle.IsValid(&err)) throw InputError(err);
  if (!(cfg.chassis.drive_share_front >= 0.0 && cfg.chassis.drive_share_front <= 1.0))
    throw InputError(fmt::format("chassis.drive_share_front: expected a number in [0, 1], found {}", cfg.chassis.drive_share_front));
  if (!cfg.steering.IsValid(&err)) throw InputError(err);
  (void)WrittenVehicle(cfg);
}

}  // namespace

void CheckSimulation(const SimulationConfig& cfg) {
  CheckConfig(cfg);
  // The scenario (its parameters, per road where they differ), and the
  // samples the drive asks for (a distance-driven drive checks its own).
  if (cfg.mode == RoadMode::kConcat) {
    const double total = ConcatSamples(cfg);
    CheckSamples(total);
  } else {
    const int runs = cfg.mode == RoadMode::kContinuous ? static_cast<int>(cfg.roads.size()) : 1;
    const Scenario sc = BuildScenario(cfg.scenario, cfg.scenario_params, runs);
    if (!(cfg.distance_m > 0.0)) CheckSamples(sc.duration_s * cfg.rate_hz);
  }
}

Dataset Simulate(const SimulationConfig& cfg) {
  CheckConfig(cfg);
  std::string err;

  const auto tf = CreateTireModel(cfg.tire_model, AxleTireParams(cfg, true));
  const auto tr = CreateTireModel(cfg.tire_model, AxleTireParams(cfg, false));
  const int substeps = std::max(1, static_cast<int>(std::ceil(cfg.min_internal_rate_hz / cfg.rate_hz - 1e-9)));
  const SensorOptions sensors = cfg.noise ? cfg.sensors : SensorOptions::None();

  Dataset ds;
  Rng rng(cfg.seed);
  // The second stream: the seed through a fixed odd multiplier (any fixed map
  // of the seed would do; this one keeps neighbouring seeds far apart).
  Rng rng_extra(cfg.seed * 0x9E3779B97F4A7C15ull + 1);
  Recorder rec(ds, sensors, cfg.noise, rng, rng_extra, cfg.rate_hz, tf->HasAligningMoment(), cfg.vehicle, cfg.steering);
  auto mu_right = [&](std::size_t i) { return cfg.mu_right.empty() ? cfg.roads[i].mu : cfg.mu_right[i]; };
  auto segment_mu = [&](std::size_t i) { return mu_right(i) == cfg.roads[i].mu ? cfg.roads[i].mu : kNaN; };

  std::string roads_text;
  for (const auto& r : cfg.roads) roads_text += (roads_text.empty() ? "" : "-") + r.name;

  if (!cfg.road_start_m.empty() || cfg.distance_m != 0.0) {
    if (cfg.mode != RoadMode::kContinuous)
      throw InputError("stretches: road layouts at given distances need a continuous drive");
    if (cfg.road_start_m.empty()) throw InputError("distance_m: needs stretches (a road layout at given distances)");
    if (cfg.road_start_m.size() != cfg.roads.size())
      throw InputError(fmt::format("stretches: one start per road expected ({} roads, {} starts)", cfg.roads.size(), cfg.road_start_m.size()));
    if (cfg.road_start_m.front() != 0.0) throw InputError("stretches: the first stretch starts at 0 m");
    for (std::size_t i = 1; i < cfg.road_start_m.size(); ++i)
      if (!std::isfinite(cfg.road_start_m[i]) || !(cfg.road_start_m[i] > cfg.road_start_m[i - 1]))
        throw InputError(fmt::format("stretches: at_m must increase, found {} after {}", cfg.road_start_m[i], cfg.road_start_m[i - 1]));
    if (!std::isfinite(cfg.distance_m) || cfg.distance_m < 0.0 || (cfg.distance_m > 0.0 && !(cfg.distance_m > cfg.road_start_m.back())))
      throw InputError(fmt::format("distance_m: expected a length beyond the last stretch's start ({} m), found {}", cfg.road_start_m.back(),
                                   cfg.distance_m));
  }

  RunInfo info;  // of the continuous drive
  if (cfg.mode == RoadMode::kContinuous && !cfg.road_start_m.empty()) {
    // Stretches at given distances: the scenario repeated until the cg has
    // covered the drive's length (one spare run for a car slower than its
    // reference, e.g. ploughing on ice).
    const Scenario one = BuildScenario(cfg.scenario, cfg.scenario_params, 1);
    if (!(one.run_length_m > 0.0)) throw InputError(fmt::format("stretches: scenario '{}' covers no distance", cfg.scenario));
    const double length_m = cfg.distance_m > 0.0 ? cfg.distance_m : cfg.road_start_m.back() + one.run_length_m;
    const double runs = std::ceil(length_m / one.run_length_m - 1e-9);
    CheckSamples(runs * one.duration_s * cfg.rate_hz);
    if ((runs + 1.0) * one.duration_s > 86400.0)
      throw InputError(fmt::format("distance_m: {} m is {} runs of scenario '{}', more than 24 h", length_m, runs, cfg.scenario));
    const Scenario sc = BuildScenario(cfg.scenario, cfg.scenario_params, static_cast<int>(runs) + 1);
    std::vector<RoadStretch> stretches;
    for (std::size_t i = 0; i < cfg.roads.size(); ++i)
      stretches.push_back({i == 0 ? -1e12 : cfg.road_start_m[i], cfg.roads[i].mu, mu_right(i), cfg.roads[i].name});
    const Road road(stretches);
    info = RunOnce(cfg, sc, road, *tf, *tr, 0, substeps, rec, length_m);
  } else if (cfg.mode == RoadMode::kContinuous) {
    const Scenario sc = BuildScenario(cfg.scenario, cfg.scenario_params, static_cast<int>(cfg.roads.size()));
    CheckSamples(sc.duration_s * cfg.rate_hz);
    const double run_m = sc.run_length_m;  // one run of the scenario per road
    std::vector<RoadStretch> stretches;
    for (std::size_t i = 0; i < cfg.roads.size(); ++i)
      stretches.push_back({i == 0 ? -1e12 : run_m * static_cast<double>(i), cfg.roads[i].mu, mu_right(i), cfg.roads[i].name});
    const Road road(stretches);
    info = RunOnce(cfg, sc, road, *tf, *tr, 0, substeps, rec);
  }
  if (cfg.mode == RoadMode::kContinuous) {
    const std::size_t n = ds.rows();
    for (std::size_t i = 0; i < cfg.roads.size(); ++i) {
      const std::size_t first = i == 0 ? 0 : info.crossing_samples[i - 1];
      const std::size_t last = (i + 1 < cfg.roads.size() ? info.crossing_samples[i] : n);
      if (last <= first) continue;  // the drive ended before this stretch
      ds.meta.segments.push_back({static_cast<double>(first) / cfg.rate_hz, static_cast<double>(last - 1) / cfg.rate_hz,
                                  cfg.roads[i].name, segment_mu(i)});
    }
  } else {
    const double total = ConcatSamples(cfg);
    CheckSamples(total);  // before any run: a run that cannot finish does not start
    rec.Reserve(static_cast<std::size_t>(std::ceil(total)) + cfg.roads.size());  // every run's rows, once
    for (std::size_t i = 0; i < cfg.roads.size(); ++i) {
      std::map<std::string, double> params = cfg.scenario_params;
      if (!cfg.road_params.empty())
        for (const auto& [k, v] : cfg.road_params[i]) params[k] = v;
      const Scenario sc = BuildScenario(cfg.scenario, params, 1);
      const Road road({RoadStretch{-1e12, cfg.roads[i].mu, mu_right(i), cfg.roads[i].name}});
      const std::size_t offset = ds.rows();
      RunOnce(cfg, sc, road, *tf, *tr, offset, substeps, rec);
      ds.meta.segments.push_back({static_cast<double>(offset) / cfg.rate_hz,
                                  static_cast<double>(ds.rows() - 1) / cfg.rate_hz, cfg.roads[i].name, segment_mu(i)});
    }
  }

  ds.meta.name = cfg.name.empty() ? cfg.scenario + "-" + roads_text : cfg.name;
  const char* mode = cfg.mode == RoadMode::kContinuous ? "continuous drive" : cfg.mode == RoadMode::kConcat ? "concatenated runs" : "single run";
  const std::string noise_name = cfg.noise ? cfg.noise_profile : "none";
  const std::string tire_text = cfg.tire_preset.empty() ? cfg.tire_model : cfg.tire_preset + " (" + cfg.tire_model + ")";
  ds.meta.description = fmt::format("mubench simulation: {} on {} ({}), {} tire truth, noise {}", cfg.scenario, roads_text,
                                    mode, tire_text, noise_name);
  if (!cfg.vehicle_preset.empty()) ds.meta.description += ", vehicle " + cfg.vehicle_preset;
  if (cfg.vehicle_mismatch.any()) ds.meta.description += ", vehicle description mismatched";
  ds.meta.sample_rate_hz = cfg.rate_hz;
  ds.meta.vehicle = WrittenVehicle(cfg);
  nlohmann::ordered_json src;
  src["generator"] = cfg.generator.empty() ? "mubench simulate" : cfg.generator;
  src["seed"] = cfg.seed;
  src["scenario"] = cfg.scenario;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& [k, v] : cfg.scenario_params) params[k] = v;
  src["scenario_params"] = params;
  if (!cfg.road_params.empty()) {
    nlohmann::ordered_json per_road = nlohmann::ordered_json::array();
    for (const auto& m : cfg.road_params) {
      nlohmann::ordered_json o = nlohmann::ordered_json::object();
      for (const auto& [k, v] : m) o[k] = v;
      per_road.push_back(o);
    }
    src["road_params"] = per_road;
  }
  src["mode"] = cfg.mode == RoadMode::kContinuous ? "continuous" : cfg.mode == RoadMode::kConcat ? "concat" : "single";
  if (!cfg.road_start_m.empty()) {
    nlohmann::ordered_json layout = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < cfg.roads.size(); ++i) {
      nlohmann::ordered_json st = {{"at_m", cfg.road_start_m[i]}, {"road", cfg.roads[i].name}, {"mu", cfg.roads[i].mu}};
      if (!cfg.mu_right.empty()) st["mu_right"] = cfg.mu_right[i];
      layout.push_back(st);
    }
    src["stretches"] = layout;
    if (cfg.distance_m > 0.0) src["distance_m"] = cfg.distance_m;
  }
  src["tire_model"] = cfg.tire_model;
  src["tire_stiffness_scale"] = cfg.tire.stiffness_scale;
  src["tire_load_sensitivity_p"] = AxleTireParams(cfg, true).load_sensitivity_p;
  // Written only when they say something the keys above do not, so that the
  // default run's files stay what they were.
  if (!cfg.tire_preset.empty()) src["tire_preset"] = cfg.tire_preset;
  {
    const TireParams defaults;
    bool differs = !cfg.tire_preset.empty();
    nlohmann::ordered_json tp = nlohmann::ordered_json::object();
    for (const auto& k : TireParams::Keys()) {
      tp[k.name] = cfg.tire.*(k.member);
      differs = differs || (k.member != &TireParams::stiffness_scale && cfg.tire.*(k.member) != defaults.*(k.member));
    }
    if (differs) src["tire_params"] = tp;
  }
  if (!cfg.vehicle_preset.empty()) src["vehicle_preset"] = cfg.vehicle_preset;
  if (!cfg.vehicle_preset.empty() || cfg.chassis.drive_share_front != 1.0) src["drive_share_front"] = cfg.chassis.drive_share_front;
  src["noise"] = noise_name;
  if (cfg.vehicle_mismatch.any())
    src["vehicle_mismatch"] = {{"mass", cfg.vehicle_mismatch.mass},
                               {"cornering_stiffness", cfg.vehicle_mismatch.cornering_stiffness},
                               {"cg_position", cfg.vehicle_mismatch.cg_position}};
  src["internal_rate_hz"] = cfg.rate_hz * substeps;
  ds.meta.source = src;
  return ds;
}

}  // namespace mubench
