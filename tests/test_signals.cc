// The simulator's longitudinal and moment signals (fx_*, kappa_*, mz_*,
// true_mz_*, steer_torque) and the vehicle keys behind steer_torque: which
// columns each tire family gets, measured equals truth without noise, the
// documented noise, the steering torque's sign and its model on a steady
// circle, old files without the new keys, and `inspect` listing the groups.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/dataset_io.h"
#include "core/dataset_summary.h"
#include "core/error.h"
#include "datasets/simulator.h"
#include "datasets/steering.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::CleanConfig;

std::string W(const char* p, int w) { return std::string(p) + std::string(kWheelNames[w]); }

TEST(Signals, EveryFamilyGetsSlipAndForceColumnsAndMomentsWhereItHasThem) {
  for (const char* family : {"magic_formula", "tmeasy", "brush", "dugoff"}) {
    SimulationConfig cfg = CleanConfig("chicane");
    cfg.tire_model = family;
    cfg.scenario_params["duration_s"] = 1.0;
    const Dataset ds = Simulate(cfg);
    const bool moments = std::string(family) != "dugoff";
    for (int w = 0; w < kNumWheels; ++w) {
      EXPECT_TRUE(ds.Has(W("fx_", w))) << family;
      EXPECT_TRUE(ds.Has(W("kappa_", w))) << family;
      EXPECT_EQ(ds.Has(W("mz_", w)), moments) << family;
      EXPECT_EQ(ds.Has(W("true_mz_", w)), moments) << family;
    }
    EXPECT_EQ(ds.Has("steer_torque"), moments) << family;
  }
}

TEST(Signals, WithoutNoiseMeasuredEqualsTruth) {
  const Dataset ds = Simulate(CleanConfig("slalom", "wet"));
  for (int w = 0; w < kNumWheels; ++w) {
    EXPECT_EQ(ds.Get(W("fx_", w)), ds.Get(W("true_fx_", w)));
    EXPECT_EQ(ds.Get(W("kappa_", w)), ds.Get(W("true_kappa_", w)));
    EXPECT_EQ(ds.Get(W("mz_", w)), ds.Get(W("true_mz_", w)));
  }
}

TEST(Signals, NoiseHasTheDocumentedSpreadAndLeavesTheOtherColumnsAsTheyWere) {
  SimulationConfig cfg = CleanConfig("slalom");
  cfg.noise = true;
  cfg.scenario_params["duration_s"] = 6.0;
  const Dataset noisy = Simulate(cfg);
  const SensorOptions s;
  auto spread = [&](const std::string& measured, const std::string& truth) {
    const auto& m = noisy.Get(measured);
    const auto& t = noisy.Get(truth);
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < m.size(); ++i) sum += m[i] - t[i], sum2 += (m[i] - t[i]) * (m[i] - t[i]);
    const double n = static_cast<double>(m.size()), mean = sum / n;
    return std::sqrt(sum2 / n - mean * mean);
  };
  EXPECT_NEAR(spread("fx_fl", "true_fx_fl"), s.fx.sigma, 0.05 * s.fx.sigma);
  EXPECT_NEAR(spread("mz_fr", "true_mz_fr"), s.mz.sigma, 0.05 * s.mz.sigma);
  EXPECT_NEAR(spread("kappa_rl", "true_kappa_rl"), s.kappa.sigma, 0.05 * s.kappa.sigma);
  // The columns that existed before these signals draw from their own
  // generator: the same run with the new signals' noise switched off gives
  // them bit for bit.
  cfg.sensors.fx = cfg.sensors.mz = cfg.sensors.kappa = cfg.sensors.steer_torque = SensorNoise{};
  const Dataset quiet = Simulate(cfg);
  for (const char* name : {"ax", "ay", "yaw_rate", "steer", "omega_fl", "fy_fl", "fz_rr", "alpha_rl", "defl_fr"})
    EXPECT_EQ(noisy.Get(name), quiet.Get(name)) << name;
  EXPECT_EQ(quiet.Get("fx_fl"), quiet.Get("true_fx_fl"));
}

TEST(Signals, SteerTorqueHoldsTheWheelsAgainstTheAligningMomentOnACircle) {
  SimulationConfig cfg = CleanConfig("circle");
  cfg.scenario_params = {{"accel_mps2", 0.0}, {"start_speed_kmh", 50.0}, {"duration_s", 12.0}};
  const Dataset ds = Simulate(cfg);
  const std::size_t i = ds.rows() - 1;  // steady: the car has settled on the left-hand circle
  const auto& mz_fl = ds.Get("true_mz_fl");
  const auto& fy_fl = ds.Get("true_fy_fl");
  ASSERT_GT(fy_fl[i], 1000.0);  // left turn: the front tires push left
  EXPECT_LT(mz_fl[i], 0.0);     // and their moments turn the wheels back to the right
  const double torque = ds.Get("steer_torque")[i];
  EXPECT_GT(torque, 0.5);  // so the driver holds them left (positive), a few N m
  EXPECT_LT(torque, 10.0);
  // The model of datasets/steering.h from the written columns (the steering is
  // at rest on a steady circle: the friction is the tanh of a near-zero rate).
  const VehicleParams& v = cfg.vehicle;
  const double m_axis = mz_fl[i] + ds.Get("true_mz_fr")[i] - v.mechanical_trail_m * (fy_fl[i] + ds.Get("true_fy_fr")[i]);
  EXPECT_NEAR(torque, -m_axis / v.steering_ratio / (1.0 + cfg.steering.assist_gain), 0.02);
  // Doubling the mechanical trail raises the torque by the trail's share.
  SimulationConfig more = cfg;
  more.vehicle.mechanical_trail_m *= 2.0;
  const double torque2 = Simulate(more).Get("steer_torque")[i];
  const double trail_share = v.mechanical_trail_m * (fy_fl[i] + ds.Get("true_fy_fr")[i]) / v.steering_ratio / (1.0 + cfg.steering.assist_gain);
  EXPECT_NEAR(torque2 - torque, trail_share, 1e-6);  // the torque does not act back on the car
}

TEST(Signals, SteeringFrictionOpposesTheMotionAndAssistDividesTheTorque) {
  SteeringSystem s;
  EXPECT_NEAR(SteerColumnTorque(s, 16.0, 0.02, 0.0, 0.0, 0.0, 0.0, 1.0), s.friction_nm / (1 + s.assist_gain), 1e-9);
  EXPECT_NEAR(SteerColumnTorque(s, 16.0, 0.02, 0.0, 0.0, 0.0, 0.0, -1.0), -s.friction_nm / (1 + s.assist_gain), 1e-9);
  EXPECT_EQ(SteerColumnTorque(s, 16.0, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0);
  // A 100 N m moment pushing the wheels right takes 100 / 16 / 3 N m at the column.
  EXPECT_NEAR(SteerColumnTorque(s, 16.0, 0.0, -50.0, -50.0, 0.0, 0.0, 0.0), 100.0 / 16.0 / 3.0, 1e-12);
  s.assist_gain = 0.0;
  EXPECT_NEAR(SteerColumnTorque(s, 16.0, 0.02, 0.0, 0.0, 1000.0, 1000.0, 0.0), 40.0 / 16.0, 1e-12);
  std::string err;
  s.friction_rate_rad_s = 0.0;
  EXPECT_FALSE(s.IsValid(&err));
  EXPECT_NE(err.find("friction_rate_rad_s"), std::string::npos);
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.steering.assist_gain = -1.0;
  EXPECT_THROW(Simulate(cfg), InputError);
}

TEST(Signals, FilesWithoutTheSteeringKeysAreReadWithTheirDefaults) {
  testing::TempDir dir;
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.scenario_params["duration_s"] = 0.5;
  Dataset ds = Simulate(cfg);
  WriteDataset(ds, dir / "new");
  const std::string json = testing::ReadText(dir / "new.json");
  EXPECT_NE(json.find("\"steering_ratio\": 16.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"mechanical_trail_m\": 0.02"), std::string::npos);
  std::vector<std::string> warnings;
  const Dataset back = ReadDataset(dir / "new", &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // every new column is known
  EXPECT_EQ(back.meta.vehicle.steering_ratio, 16.0);
  // A version-1 file from before: no keys, no new columns.
  ds.meta.vehicle.defaulted_keys = {"steering_ratio", "mechanical_trail_m"};
  Dataset old;
  old.meta = ds.meta;
  for (const char* name : {"t", "ax", "ay", "yaw_rate", "steer", "vx"}) old.AddColumn(name, ds.Get(name));
  WriteDataset(old, dir / "old");
  EXPECT_EQ(testing::ReadText(dir / "old.json").find("steering_ratio"), std::string::npos);
  const Dataset read_old = ReadDataset(dir / "old", &warnings);
  EXPECT_EQ(read_old.meta.vehicle.steering_ratio, VehicleParams{}.steering_ratio);
  EXPECT_EQ(read_old.meta.vehicle.mechanical_trail_m, VehicleParams{}.mechanical_trail_m);
  EXPECT_TRUE(read_old.meta.vehicle.defaulted_keys.count("steering_ratio"));
  const DatasetSummary s = Summarize(read_old);
  for (const char* g : {"steer_torque", "fx_*", "mz_*", "kappa_*", "true_mz_*"})
    EXPECT_NE(std::find(s.optional_absent.begin(), s.optional_absent.end(), g), s.optional_absent.end()) << g;
  const DatasetSummary n = Summarize(back);
  for (const char* g : {"steer_torque", "fx_*", "mz_*", "kappa_*", "true_mz_*", "true_kappa_*"})
    EXPECT_NE(std::find(n.optional_present.begin(), n.optional_present.end(), g), n.optional_present.end()) << g;
}

}  // namespace
}  // namespace mubench
