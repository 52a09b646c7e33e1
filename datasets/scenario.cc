#include "datasets/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

constexpr double kKmh = 1.0 / 3.6;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

// A demanded acceleration that rises linearly from 0 at t0 to `level` over
// `ramp`, holds `hold` and then returns to 0; Integral(t) is the speed it adds.
struct AccelProfile {
  double t0, ramp, hold, level;  // s, s, s, m/s^2 (signed)
  double Integral(double t) const {
    if (t <= t0) return 0.0;
    const double tr = t - t0;
    if (tr < ramp) return level * tr * tr / (2.0 * ramp);
    const double th = std::min(tr - ramp, hold);
    return level * (0.5 * ramp + th);
  }
};

// Distance covered in [0, run_s] at the speed reference (midpoint rule).
double RunLength(const std::function<double(double)>& v, double run_s) {
  constexpr int kSteps = 2000;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) sum += v(run_s * (i + 0.5) / kSteps);  // midpoints: v(run_s) is the next run's start
  return sum * run_s / kSteps;
}

}  // namespace

double ParamLimit(std::string_view key) {
  auto ends = [&](std::string_view suffix) { return key.size() >= suffix.size() && key.substr(key.size() - suffix.size()) == suffix; };
  // By unit: beyond these no car drives (docs/simulator.md, "Parameter limits").
  if (ends("_kmh")) return 500.0;
  if (ends("_mps2")) return 50.0;
  if (ends("_g")) return 5.0;
  if (ends("_rad")) return 1.5;
  if (ends("_hz")) return 100.0;
  if (ends("_s")) return 86400.0;
  if (ends("_m")) return 1e5;
  if (key == "abs_slip") return 1.0;
  return 1e4;  // counts and scales: cones, cycles, curviness
}

const std::vector<ScenarioInfo>& BuiltinScenarios() {
  static const std::vector<ScenarioInfo> list = {
      {"chicane",
       "the seed paper's chicane: two sine periods of lateral offset at constant speed (about 4 m/s^2 on a dry road)",
       {{"speed_kmh", 60.0, "constant speed (km/h)"},
        {"amplitude_m", 1.25, "lateral offset amplitude of the path (m)"},
        {"wavelength_m", 60.0, "length of one left-right period (m)"},
        {"cycles", 2.0, "number of periods"},
        {"start_m", 10.0, "straight lead-in before the first bend (m)"},
        {"duration_s", 9.39, "duration (s); 9.39 s = 4000 samples at 426 Hz"}}},
      {"double_lane_change",
       "ISO 3888-1 double lane change: 15 m entry, 30 m transition, 25 m side lane, 25 m transition, 30 m exit",
       {{"speed_kmh", 80.0, "constant speed (km/h)"},
        {"offset_m", 3.5, "lateral offset of the side lane's centre line (m)"},
        {"start_m", 10.0, "lead-in before the entry lane (m)"},
        {"duration_s", 7.0, "duration (s)"}}},
      {"slalom",
       "slalom through cones at equal spacing, constant speed",
       {{"speed_kmh", 50.0, "constant speed (km/h)"},
        {"cone_spacing_m", 18.0, "distance between cones (m)"},
        {"amplitude_m", 1.0, "lateral offset at each cone (m)"},
        {"cones", 8.0, "number of cones"},
        {"start_m", 10.0, "lead-in before the first cone (m)"},
        {"duration_s", 12.0, "duration (s)"}}},
      {"sine_steer",
       "open-loop sinusoidal steering (ISO 7401 style) at constant speed",
       {{"speed_kmh", 80.0, "constant speed (km/h)"},
        {"amplitude_rad", 0.03, "road-wheel steering amplitude (rad)"},
        {"frequency_hz", 0.5, "steering frequency (Hz)"},
        {"cycles", 3.0, "number of periods"},
        {"start_s", 1.0, "time of the first steering input (s)"},
        {"duration_s", 8.0, "duration (s)"}}},
      {"step_steer",
       "open-loop step steer (ISO 7401) at constant speed",
       {{"speed_kmh", 80.0, "constant speed (km/h)"},
        {"steer_rad", 0.03, "road-wheel steering step (rad)"},
        {"start_s", 1.0, "time of the step (s)"},
        {"duration_s", 6.0, "duration (s)"}}},
      {"circle",
       "constant-radius circle with slowly rising speed up to the friction limit (high excitation)",
       {{"radius_m", 40.0, "circle radius (m)"},
        {"start_speed_kmh", 18.0, "initial speed (km/h)"},
        {"accel_mps2", 0.35, "rate of speed increase (m/s^2)"},
        {"duration_s", 45.0, "duration (s)"}}},
      {"straight",
       "straight driving at constant speed (no lateral excitation)",
       {{"speed_kmh", 80.0, "constant speed (km/h)"}, {"duration_s", 10.0, "duration (s)"}}},
      {"traction_ramp",
       "straight-line traction: the demanded acceleration rises linearly to level_g, holds, then returns to 0 (driven wheels only)",
       {{"start_speed_kmh", 30.0, "initial speed (km/h)"},
        {"level_g", 0.2, "demanded acceleration (g): mild 0.1-0.3, hard 0.4 and more (a front-wheel drive car manages about 0.45 g on dry)"},
        {"start_s", 1.0, "start of the ramp (s)"},
        {"ramp_s", 3.0, "rise time of the demand (s)"},
        {"hold_s", 2.0, "time at level_g (s)"},
        {"duration_s", 8.0, "duration (s)"}}},
      {"braking_ramp",
       "straight-line braking: the demanded deceleration rises linearly to level_g, holds, then returns to 0 (all four wheels)",
       {{"start_speed_kmh", 100.0, "initial speed (km/h)"},
        {"level_g", 0.2, "demanded deceleration (g): mild 0.1-0.3, hard 0.5 and more"},
        {"start_s", 1.0, "start of the ramp (s)"},
        {"ramp_s", 2.0, "rise time of the demand (s)"},
        {"hold_s", 1.5, "time at level_g (s)"},
        {"duration_s", 6.0, "duration (s)"}}},
      {"abs_stop",
       "straight-line emergency stop: the brake demand jumps to level_g (beyond the grip of any road) and the ABS holds each wheel's slip near abs_slip down to end_speed_kmh",
       {{"start_speed_kmh", 100.0, "initial speed (km/h)"},
        {"level_g", 1.2, "demanded deceleration (g), above the road's limit so that the ABS works"},
        {"abs_slip", 0.12, "|kappa| the ABS holds (the centre of the slip limiter's band)"},
        {"end_speed_kmh", 10.0, "speed at which the stop ends and the speed is held (km/h; where a real ABS hands over)"},
        {"start_s", 1.0, "start of the braking (s)"},
        {"ramp_s", 0.2, "rise time of the demand (s)"},
        {"duration_s", 6.0, "duration (s)"}}},
      {"brake_in_turn",
       "brake in a turn: a steady circle at constant speed, then the demanded deceleration rises to level_g and holds (combined slip)",
       {{"radius_m", 60.0, "circle radius (m)"},
        {"speed_kmh", 60.0, "speed on the circle (km/h; 60 km/h on 60 m: 4.6 m/s^2 lateral)"},
        {"level_g", 0.3, "demanded deceleration (g)"},
        {"start_s", 5.0, "start of the braking (s), after the car has settled on the circle"},
        {"ramp_s", 0.5, "rise time of the demand (s)"},
        {"hold_s", 2.0, "time at level_g (s)"},
        {"duration_s", 8.0, "duration (s)"}}},
      {"country_road",
       "a long drive on a winding road: bends of 145 m radius and wider from three superposed waves, speed varying around its mean",
       {{"speed_kmh", 70.0, "mean speed (km/h)"},
        {"speed_swing_kmh", 10.0, "amplitude of the speed variation (km/h)"},
        {"speed_period_s", 90.0, "period of the speed variation (s)"},
        {"curviness", 1.0, "scale of the lateral wave amplitudes (1: 10, 2.5 and 0.4 m at 400, 200 and 90 m)"},
        {"duration_s", 600.0, "duration (s)"}}},
  };
  return list;
}

const ScenarioInfo* FindScenario(const std::string& name) {
  for (const auto& s : BuiltinScenarios())
    if (s.name == name) return &s;
  return nullptr;
}

Scenario BuildScenario(const std::string& name, const std::map<std::string, double>& overrides, int repeats) {
  const ScenarioInfo* info = FindScenario(name);
  if (!info) {
    std::string valid;
    for (const auto& s : BuiltinScenarios()) valid += (valid.empty() ? "" : ", ") + s.name;
    throw InputError(fmt::format("unknown scenario '{}'; valid: {}", name, valid));
  }
  std::map<std::string, double> p;
  for (const auto& prm : info->params) p[prm.key] = prm.value;
  for (const auto& [k, v] : overrides) {
    if (!p.count(k)) {
      std::string valid;
      for (const auto& prm : info->params) valid += (valid.empty() ? "" : ", ") + prm.key;
      throw InputError(fmt::format("scenario '{}': unknown parameter '{}'; valid: {}", name, k, valid));
    }
    if (!std::isfinite(v)) throw InputError(fmt::format("scenario '{}': parameter '{}' must be finite", name, k));
    if (const double lim = ParamLimit(k); std::abs(v) > lim)
      throw InputError(fmt::format("scenario '{}': parameter '{}' must be at most {} in magnitude, found {} (docs/simulator.md, \"Parameter limits\")",
                                   name, k, lim, v));
    p[k] = v;
  }
  auto positive = [&](const char* key) {
    if (!(p.at(key) > 0.0)) throw InputError(fmt::format("scenario '{}': parameter '{}' must be positive, found {}", name, key, p.at(key)));
    return p.at(key);
  };
  if (repeats < 1) throw InputError("scenario repeats must be at least 1");

  Scenario sc;
  sc.name = name;
  const double run_s = positive("duration_s");
  if (run_s * repeats > 86400.0)
    throw InputError(fmt::format("scenario '{}': duration_s x runs must be at most 86400 s (24 h), found {}", name, run_s * repeats));
  sc.duration_s = run_s * repeats;
  auto periodic_t = [run_s](double t) { return std::fmod(std::max(t, 0.0), run_s); };

  if (name == "circle") {
    const double r = positive("radius_m"), v0 = positive("start_speed_kmh") * kKmh, a = p.at("accel_mps2");
    sc.initial_speed_mps = v0;
    sc.speed_ref_mps = [=](double t) { return std::max(1.0, v0 + a * periodic_t(t)); };
    sc.run_length_m = v0 * run_s + 0.5 * a * run_s * run_s;
    sc.path = std::make_shared<CirclePath>(r);
    return sc;
  }
  if (name == "traction_ramp" || name == "braking_ramp" || name == "abs_stop" || name == "brake_in_turn") {
    const bool circle = name == "brake_in_turn";
    const double v0 = positive(circle ? "speed_kmh" : "start_speed_kmh") * kKmh;
    const double level = positive("level_g") * kG;
    const double ramp = p.at("ramp_s"), t0 = p.at("start_s");
    if (!(ramp >= 0.0) || !(t0 >= 0.0))
      throw InputError(fmt::format("scenario '{}': start_s and ramp_s must not be negative", name));
    const double sign = name == "traction_ramp" ? 1.0 : -1.0;
    // abs_stop: the demand holds until the end (the speed floor ends the stop).
    const double hold = name == "abs_stop" ? run_s : p.at("hold_s");
    if (!(hold >= 0.0)) throw InputError(fmt::format("scenario '{}': hold_s must not be negative", name));
    const double floor_mps = name == "abs_stop" ? p.at("end_speed_kmh") * kKmh : 1.0;
    if (!(floor_mps > 0.0 && floor_mps < v0)) {
      // Only abs_stop has end_speed_kmh; the others stop at 1 m/s.
      if (name == "abs_stop")
        throw InputError(fmt::format("scenario '{}': end_speed_kmh must be positive and below start_speed_kmh", name));
      throw InputError(fmt::format("scenario '{}': parameter '{}' must be above 3.6 km/h (the speed floor of 1 m/s), found {}", name,
                                   circle ? "speed_kmh" : "start_speed_kmh", v0 / kKmh));
    }
    const AccelProfile profile{t0, ramp, hold, sign * level};
    sc.initial_speed_mps = v0;
    // The driver follows the integral of the demand: its feed-forward is the
    // demand itself (m dv_ref/dt), its PI part corrects the rest.
    sc.speed_ref_mps = [=](double t) { return std::max(floor_mps, v0 + profile.Integral(periodic_t(t))); };
    sc.run_length_m = RunLength(sc.speed_ref_mps, run_s);
    // Room above the demand for the PI part (it adds to the feed-forward when the car lags).
    const double limit = 1.25 * level + 1.0;
    (sign > 0 ? sc.min_accel_limit_mps2 : sc.min_decel_limit_mps2) = limit;
    sc.wheel_slip_control = true;
    if (name == "abs_stop") {
      const double slip = p.at("abs_slip");
      if (!(slip > 0.05 && slip < 0.5)) throw InputError(fmt::format("scenario '{}': abs_slip must be in (0.05, 0.5), found {}", name, slip));
      sc.slip_target = slip;
      // The pedal held at level_g (after its ramp) until the car is down to
      // end_speed, then released to hold the speed. The speed reference
      // (floored at end_speed) gives the run's length.
      sc.accel_demand_mps2 = [=](double t, double vx) {
        const double tt = periodic_t(t) - t0;
        if (tt <= 0.0 || vx <= floor_mps) return 0.0;
        return -level * (ramp > 0.0 ? std::min(1.0, tt / ramp) : 1.0);
      };
    }
    if (circle) {
      sc.path = std::make_shared<CirclePath>(positive("radius_m"));
    } else {
      sc.path = std::make_shared<LateralOffsetPath>([](double) { return 0.0; });
    }
    return sc;
  }
  if (name == "country_road") {
    const double v0 = positive("speed_kmh") * kKmh, dv = p.at("speed_swing_kmh") * kKmh, period = positive("speed_period_s");
    const double k = p.at("curviness");
    if (!(dv < v0)) throw InputError(fmt::format("scenario '{}': speed_swing_kmh must be below speed_kmh", name));
    sc.initial_speed_mps = v0;
    sc.speed_ref_mps = [=](double t) { return v0 + dv * std::sin(2.0 * kPi * t / period); };
    sc.run_length_m = v0 * run_s;  // one run (the mean speed's distance)
    // Three waves of incommensurate lengths, so the bends never repeat exactly.
    sc.path = std::make_shared<LateralOffsetPath>([=](double x) {
      if (x <= 20.0) return 0.0;
      const double ramp = std::min(1.0, (x - 20.0) / 200.0);
      return ramp * k *
             (10.0 * std::sin(2.0 * kPi * x / 400.0) + 2.5 * std::sin(2.0 * kPi * x / 200.0 + 1.0) +
              0.4 * std::sin(2.0 * kPi * x / 90.0 + 2.0));
    });
    return sc;
  }
  const double v = positive("speed_kmh") * kKmh;  // every other scenario has a constant speed
  sc.initial_speed_mps = v;
  sc.speed_ref_mps = [v](double) { return v; };
  const double run_m = v * run_s;
  sc.run_length_m = run_m;
  auto periodic_x = [run_m](double x) { return std::fmod(std::max(x, 0.0), run_m); };

  if (name == "chicane") {
    const double amp = p.at("amplitude_m"), lambda = positive("wavelength_m"), cycles = positive("cycles");
    const double x0 = p.at("start_m");
    sc.path = std::make_shared<LateralOffsetPath>([=](double xw) {
      const double x = periodic_x(xw) - x0;
      if (x <= 0.0 || x >= cycles * lambda) return 0.0;
      return amp * std::sin(2.0 * kPi * x / lambda);
    });
  } else if (name == "double_lane_change") {
    const double off = p.at("offset_m"), x0 = p.at("start_m");
    sc.path = std::make_shared<LateralOffsetPath>([=](double xw) {
      const double x = periodic_x(xw) - x0;
      // Entry 0-15 m, transition 15-45, side lane 45-70, transition 70-95, exit 95-125.
      return off * (CosineStep((x - 15.0) / 30.0) - CosineStep((x - 70.0) / 25.0));
    });
  } else if (name == "slalom") {
    const double spacing = positive("cone_spacing_m"), amp = p.at("amplitude_m"), cones = positive("cones");
    const double x0 = p.at("start_m");
    sc.path = std::make_shared<LateralOffsetPath>([=](double xw) {
      // Through the cones at x0 + (k + 1/2) spacing, alternating sides.
      const double x = periodic_x(xw) - x0;
      if (x <= 0.0 || x >= cones * spacing) return 0.0;
      return amp * std::sin(kPi * x / spacing);
    });
  } else if (name == "sine_steer") {
    const double amp = p.at("amplitude_rad"), f = positive("frequency_hz"), cycles = positive("cycles"), t0 = p.at("start_s");
    sc.open_loop_steer_rad = [=](double t) {
      const double tt = periodic_t(t) - t0;
      if (tt <= 0.0 || tt >= cycles / f) return 0.0;
      return amp * std::sin(2.0 * kPi * f * tt);
    };
  } else if (name == "step_steer") {
    const double step = p.at("steer_rad"), t0 = p.at("start_s");
    sc.open_loop_steer_rad = [=](double t) { return periodic_t(t) >= t0 ? step : 0.0; };
  } else if (name == "straight") {
    sc.path = std::make_shared<LateralOffsetPath>([](double) { return 0.0; });
  }
  return sc;
}

}  // namespace mubench
