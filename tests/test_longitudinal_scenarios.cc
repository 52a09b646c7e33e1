// The manoeuvres with longitudinal excitation (traction_ramp, braking_ramp,
// abs_stop, brake_in_turn): each reaches its demanded acceleration on a dry
// road, saturates at the road's limit on ice (the ABS and traction control
// keep the slip bounded, no wheel locks), produces real slip and force, and
// runs on every road and tire family.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "datasets/scenario.h"
#include "datasets/simulator.h"
#include "datasets/vehicle_model.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::CleanConfig;

std::string W(const char* p, int w) { return std::string(p) + std::string(kWheelNames[w]); }

struct Figures {
  double mean_ax = 0;       // over the window (m/s^2)
  double mean_tire_ax = 0;  // the same without the drag: what the tires give (m/s^2)
  double peak_tire_ax = 0;  // largest |ax + drag / m| over the run (m/s^2)
  double max_abs_kappa = 0; // over the run, every wheel, while vx > 3 m/s
  double max_abs_fx = 0;    // N
  double min_wheel_speed_ratio = 1e9;  // omega R / vx while vx > 3 m/s
};

Figures Measure(const Dataset& ds, double from_s, double to_s) {
  Figures f;
  const auto& t = ds.Get("t");
  const auto& ax = ds.Get("ax");
  const auto& vx = ds.Get("true_vx");
  const ChassisParams c;
  const double m = VehicleParams{}.mass_kg;
  double sum = 0, sum_tire = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tire_ax = ax[i] + 0.5 * c.air_density_kg_m3 * c.drag_area_m2 * vx[i] * std::abs(vx[i]) / m;
    f.peak_tire_ax = std::max(f.peak_tire_ax, std::abs(tire_ax));
    if (t[i] >= from_s && t[i] <= to_s) sum += ax[i], sum_tire += tire_ax, ++n;
    if (vx[i] <= 3.0) continue;
    for (int w = 0; w < kNumWheels; ++w) {
      f.max_abs_kappa = std::max(f.max_abs_kappa, std::abs(ds.Get(W("true_kappa_", w))[i]));
      f.max_abs_fx = std::max(f.max_abs_fx, std::abs(ds.Get(W("true_fx_", w))[i]));
      f.min_wheel_speed_ratio = std::min(f.min_wheel_speed_ratio, ds.Get(W("omega_", w))[i] * VehicleParams{}.wheel_radius_m / vx[i]);
    }
  }
  f.mean_ax = n ? sum / n : 0.0;
  f.mean_tire_ax = n ? sum_tire / n : 0.0;
  return f;
}

Dataset Drive(const std::string& scenario, const std::string& road, std::map<std::string, double> params, const std::string& tire = "") {
  SimulationConfig cfg = CleanConfig(scenario, road);
  cfg.scenario_params = std::move(params);
  if (!tire.empty()) SelectTire(cfg, tire, "test");
  return Simulate(cfg);
}

constexpr double kG = 9.81;

TEST(LongitudinalScenarios, RampsReachTheirDemandOnDry) {
  struct Case {
    const char* scenario;
    double level_g, sign, hold_from_s, hold_to_s;
  };
  // Hold phases: traction 1 + 3 s of ramp, then 2 s; braking 1 + 2 s, then 1.5 s (the first 0.3 s of each left to settle).
  for (const Case& c : {Case{"traction_ramp", 0.2, 1, 4.3, 6.0}, Case{"traction_ramp", 0.35, 1, 4.3, 6.0},
                        Case{"braking_ramp", 0.2, -1, 3.3, 4.5}, Case{"braking_ramp", 0.7, -1, 3.3, 4.5}}) {
    const Dataset ds = Drive(c.scenario, "dry", {{"level_g", c.level_g}});
    const Figures f = Measure(ds, c.hold_from_s, c.hold_to_s);
    std::printf("%s %.2f g on dry: mean ax %.3f m/s^2 (%.3f g), max |kappa| %.4f, max |fx| %.0f N\n", c.scenario, c.level_g, f.mean_ax,
                f.mean_ax / kG, f.max_abs_kappa, f.max_abs_fx);
    EXPECT_NEAR(f.mean_ax, c.sign * c.level_g * kG, 0.03 * c.level_g * kG) << c.scenario << " " << c.level_g;
    EXPECT_GT(f.max_abs_kappa, 0.004) << c.scenario;  // real slip, not a rolling wheel
    EXPECT_GT(f.max_abs_fx, 1000.0) << c.scenario;
    EXPECT_LT(f.max_abs_kappa, 0.13) << c.scenario;
  }
}

TEST(LongitudinalScenarios, AbsStopBrakesAtTheRoadsLimitAndNoWheelLocks) {
  for (const char* road : {"dry", "wet", "snow", "ice"}) {
    const Dataset ds = Drive("abs_stop", road, {});
    const double mu = ParseRoadState(road, "test").mu;
    // The ABS phase: from 0.5 s after the demand until the car is 5 km/h above the end speed.
    const auto& t = ds.Get("t");
    const auto& vx = ds.Get("true_vx");
    double to = t.back();
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > 1.5 && vx[i] < 15.0 / 3.6) {
        to = t[i];
        break;
      }
    const Figures f = Measure(ds, 1.5, to);
    std::printf("abs_stop on %s (mu %.2f): mean ax %.3f m/s^2, tires alone %.3f m/s^2 = %.3f mu g, max |kappa| %.3f, min omega R / vx %.3f\n",
                road, mu, f.mean_ax, f.mean_tire_ax, -f.mean_tire_ax / (mu * kG), f.max_abs_kappa, f.min_wheel_speed_ratio);
    EXPECT_LT(f.peak_tire_ax, mu * kG * 1.02) << road;  // never beyond the road's limit
    EXPECT_GT(-f.mean_tire_ax, 0.5 * mu * kG) << road;  // and close to it
    // The ABS holds every wheel's slip in its band (0.095 to 0.145 around
    // abs_slip 0.12): the median over the phase inside it, the transients
    // (when the pedal comes in) bounded; no wheel locks.
    for (int w = 0; w < kNumWheels; ++w) {
      std::vector<double> k;
      const auto& kappa = ds.Get(W("true_kappa_", w));
      for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] >= 1.5 && t[i] <= to) k.push_back(std::abs(kappa[i]));
      std::nth_element(k.begin(), k.begin() + static_cast<long>(k.size() / 2), k.end());
      const double median = k[k.size() / 2];
      std::printf("  %s median |kappa| %.3f\n", std::string(kWheelNames[w]).c_str(), median);
      EXPECT_GT(median, 0.095 - 0.005) << road << " " << kWheelNames[w];
      EXPECT_LT(median, 0.145) << road << " " << kWheelNames[w];
    }
    EXPECT_LT(f.max_abs_kappa, 0.2) << road;
    EXPECT_GT(f.min_wheel_speed_ratio, 0.8) << road;
  }
  // On dry the stop reaches most of the friction (the default MF's peak slip is near abs_slip there).
  const Figures dry = Measure(Drive("abs_stop", "dry", {}), 1.5, 3.5);
  EXPECT_GT(-dry.mean_ax, 0.8 * 0.9 * kG);
}

TEST(LongitudinalScenarios, OnIceDemandsSaturateAtTheRoadsLimit) {
  for (const char* scenario : {"traction_ramp", "braking_ramp", "brake_in_turn"}) {
    const Dataset ds = Drive(scenario, "ice", {{"level_g", 0.3}});
    const Figures f = Measure(ds, 0.0, 1e9);
    std::printf("%s 0.3 g on ice: peak |ax + drag/m| %.3f m/s^2 (mu g = %.3f), max |kappa| %.3f\n", scenario, f.peak_tire_ax, 0.05 * kG,
                f.max_abs_kappa);
    EXPECT_LT(f.peak_tire_ax, 0.05 * kG * 1.02) << scenario;  // the demand (6 mu g) is not met
    EXPECT_GT(f.peak_tire_ax, 0.3 * 0.05 * kG) << scenario;   // but the tires do work
    EXPECT_LT(f.max_abs_kappa, 0.16) << scenario;
    EXPECT_GT(f.min_wheel_speed_ratio, 0.8) << scenario;
  }
}

TEST(LongitudinalScenarios, BrakeInTurnBrakesOnTheCircle) {
  const Dataset ds = Drive("brake_in_turn", "dry", {});
  const Figures steady = Measure(ds, 3.5, 4.9);
  const Figures braking = Measure(ds, 5.8, 7.4);
  const auto& ay = ds.Get("ay");
  const auto& t = ds.Get("t");
  double ay_steady = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 3.5 && t[i] < 4.9) ay_steady += ay[i], ++n;
  ay_steady /= n;
  std::printf("brake_in_turn on dry: ay %.2f m/s^2 before braking, ax %.3f then %.3f m/s^2, max |kappa| %.4f\n", ay_steady, steady.mean_ax,
              braking.mean_ax, braking.max_abs_kappa);
  const double v = 60.0 / 3.6;
  EXPECT_NEAR(ay_steady, v * v / 60.0, 0.1 * v * v / 60.0);  // on the circle (plus g sin(roll))
  EXPECT_NEAR(steady.mean_ax, 0.0, 0.1);
  EXPECT_NEAR(braking.mean_ax, -0.3 * kG, 0.05 * 0.3 * kG);
  EXPECT_GT(braking.max_abs_fx, 1000.0);
}

TEST(LongitudinalScenarios, RunOnEveryRoadAndTireFamily) {
  for (const char* scenario : {"traction_ramp", "braking_ramp", "abs_stop", "brake_in_turn"})
    for (const char* tire : {"magic_formula", "tmeasy", "brush", "dugoff"})
      for (const char* road : {"dry", "wet", "snow", "ice"}) {
        const Dataset ds = Drive(scenario, road, {{"level_g", 0.5}}, tire);
        const Figures f = Measure(ds, 0.0, 1e9);
        const double mu = ParseRoadState(road, "test").mu;
        ASSERT_GT(ds.rows(), 1000u);
        // The slip limiter's band ends at 0.13 (0.145 for abs_stop); a wheel overshoots it
        // by a few hundredths while the torque comes in, never towards locking.
        EXPECT_LT(f.max_abs_kappa, 0.25) << scenario << " " << tire << " " << road;
        EXPECT_GT(f.min_wheel_speed_ratio, 0.75) << scenario << " " << tire << " " << road;
        EXPECT_GT(f.max_abs_fx, 0.3 * mu * 3000.0) << scenario << " " << tire << " " << road;
        EXPECT_LT(f.peak_tire_ax, mu * kG * 1.02) << scenario << " " << tire << " " << road;
      }
}

TEST(LongitudinalScenarios, BadParametersAreInputErrors) {
  EXPECT_THROW(BuildScenario("abs_stop", {{"abs_slip", 0.9}}), InputError);
  EXPECT_THROW(BuildScenario("abs_stop", {{"end_speed_kmh", 200.0}}), InputError);
  EXPECT_THROW(BuildScenario("braking_ramp", {{"level_g", 0.0}}), InputError);
  EXPECT_THROW(BuildScenario("traction_ramp", {{"ramp_s", -1.0}}), InputError);
  EXPECT_THROW(BuildScenario("brake_in_turn", {{"hold_s", -1.0}}), InputError);
  // The run length is the distance at the speed reference.
  const Scenario sc = BuildScenario("braking_ramp", {});
  const double v0 = 100 / 3.6, a = 0.2 * kG;
  // 1 s at v0, 2 s ramp (loses a t^2 / 4), 1.5 s hold, 1.5 s coasting at the end speed.
  const double v_ramp_end = v0 - a * 1.0, v_end = v_ramp_end - a * 1.5;
  const double length = v0 * 1.0 + (v0 * 2.0 - a * 8.0 / 12.0) + 0.5 * (v_ramp_end + v_end) * 1.5 + v_end * 1.5;
  EXPECT_NEAR(sc.run_length_m, length, 1e-3);
}

}  // namespace
}  // namespace mubench
