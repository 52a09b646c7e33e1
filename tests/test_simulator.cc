// The simulator against analytic facts: linear bicycle yaw gain, Newton's second
// law on the written columns, vertical load balance and roll-model load
// transfer, the friction bound on every road, the seed's chicane excitation,
// ice, determinism, and the road layouts (concatenated, continuous, mu-split).
#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/dataset_io.h"
#include "core/error.h"
#include "datasets/scenario.h"
#include "datasets/driver.h"
#include "datasets/simulator.h"
#include "datasets/vehicle_presets.h"
#include "core/tire_presets.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::CleanConfig;

// Peak over static friction of the brush at sliding/static 0.8 (core/brush.h).
const double BrushTire_PeakOverStatic08 = [] {
  const double z = 1.0 / (3.0 - 2.0 * 0.8);
  return 3 * z * (1 - z) * (1 - z) + 0.8 * z * z * (3 - 2 * z);
}();

double MeanOver(const std::vector<double>& v, std::size_t from, std::size_t to) {
  return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to), 0.0) /
         static_cast<double>(to - from);
}

std::string W(const char* p, int w) { return std::string(p) + std::string(kWheelNames[w]); }

TEST(Simulator, SteadyCorneringMatchesLinearBicycleYawGain) {
  SimulationConfig cfg = CleanConfig("step_steer");
  cfg.scenario_params = {{"steer_rad", 0.005}, {"speed_kmh", 80.0}, {"duration_s", 8.0}};
  const Dataset ds = Simulate(cfg);
  const std::size_t n = ds.rows(), from = n - 426;
  const double r = MeanOver(ds.Get("yaw_rate"), from, n);
  const double delta = MeanOver(ds.Get("steer"), from, n);
  const double vx = MeanOver(ds.Get("vx"), from, n);
  const VehicleParams& v = cfg.vehicle;
  const double L = v.wheelbase_m();
  // Understeer gradient (rad per m/s^2) with axle stiffnesses 2 C_alpha.
  const double k_us = v.mass_kg / L *
                      (v.cg_to_rear_axle_m / (2 * v.cornering_stiffness_front_n_per_rad) -
                       v.cg_to_front_axle_m / (2 * v.cornering_stiffness_rear_n_per_rad));
  const double gain_expected = vx / (L + k_us * vx * vx);
  const double ay = MeanOver(ds.Get("ay"), from, n);
  EXPECT_LT(std::abs(ay), 1.0);  // low acceleration: the linear range
  EXPECT_NEAR(r / delta, gain_expected, 0.02 * gain_expected) << "r " << r << " delta " << delta;
}

TEST(Simulator, TireForcesEqualMassTimesMeasuredAcceleration) {
  for (const char* scenario : {"chicane", "double_lane_change"}) {
    SimulationConfig cfg = CleanConfig(scenario);
    const Dataset ds = Simulate(cfg);
    const ChassisParams chassis;
    const double m = cfg.vehicle.mass_kg;
    const auto& steer = ds.Get("steer");
    const auto& roll = ds.Get("true_roll");
    const auto& ay = ds.Get("ay");
    const auto& ax = ds.Get("ax");
    const auto& vx = ds.Get("true_vx");
    double peak_y = 0, peak_x = 0, err_y = 0, err_x = 0;
    for (std::size_t i = 0; i < ds.rows(); ++i) {
      double fx = 0, fy = 0;
      for (int w = 0; w < kNumWheels; ++w) {
        const double d = IsFront(w) ? steer[i] : 0.0;
        const double tfx = ds.Get(W("true_fx_", w))[i], tfy = ds.Get(W("true_fy_", w))[i];
        fx += tfx * std::cos(d) - tfy * std::sin(d);
        fy += tfx * std::sin(d) + tfy * std::cos(d);
      }
      fx -= 0.5 * chassis.air_density_kg_m3 * chassis.drag_area_m2 * vx[i] * std::abs(vx[i]);
      // The accelerometer senses g sin(roll) on top of the cg's acceleration.
      const double may = m * (ay[i] - kGravity * std::sin(roll[i]));
      peak_y = std::max(peak_y, std::abs(may));
      peak_x = std::max(peak_x, std::abs(m * ax[i]));
      err_y = std::max(err_y, std::abs(fy - may));
      err_x = std::max(err_x, std::abs(fx - m * ax[i]));
    }
    EXPECT_LT(err_y, 0.01 * peak_y) << scenario;
    EXPECT_LT(err_x, 0.01 * std::max(peak_y, peak_x)) << scenario;
  }
}

TEST(Simulator, VerticalLoadsSumToWeight) {
  const Dataset ds = Simulate(CleanConfig("chicane"));
  const double mg = 1500.0 * kGravity;
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    double sum = 0;
    for (int w = 0; w < kNumWheels; ++w) sum += ds.Get(W("true_fz_", w))[i];
    ASSERT_NEAR(sum, mg, 1e-6 * mg) << "row " << i;
  }
}

TEST(Simulator, SteadyLateralLoadTransferMatchesRollModel) {
  SimulationConfig cfg = CleanConfig("circle");
  cfg.scenario_params = {{"start_speed_kmh", 43.2}, {"accel_mps2", 0.0}, {"duration_s", 15.0}};
  const Dataset ds = Simulate(cfg);
  const std::size_t n = ds.rows(), from = n - 3 * 426;
  const VehicleParams& v = cfg.vehicle;
  const double roll = MeanOver(ds.Get("true_roll"), from, n);
  const double ay = MeanOver(ds.Get("ay"), from, n) - kGravity * std::sin(roll);
  ASSERT_GT(ay, 3.0);
  const double m = v.mass_kg, h = v.cg_height_m - v.roll_axis_height_m;
  const double k = v.roll_stiffness_front_nm_per_rad + v.roll_stiffness_rear_nm_per_rad;
  const double phi = m * ay * h / (k - m * kGravity * h);
  EXPECT_NEAR(roll, phi, 0.05 * phi);
  const double m_front = m * v.cg_to_rear_axle_m / v.wheelbase_m(), m_rear = m - m_front;
  const double df = (v.roll_stiffness_front_nm_per_rad * phi + m_front * ay * v.roll_axis_height_m) / v.track_front_m;
  const double dr = (v.roll_stiffness_rear_nm_per_rad * phi + m_rear * ay * v.roll_axis_height_m) / v.track_rear_m;
  const double df_sim = 0.5 * (MeanOver(ds.Get("true_fz_fr"), from, n) - MeanOver(ds.Get("true_fz_fl"), from, n));
  const double dr_sim = 0.5 * (MeanOver(ds.Get("true_fz_rr"), from, n) - MeanOver(ds.Get("true_fz_rl"), from, n));
  EXPECT_NEAR(df_sim, df, 0.05 * df);
  EXPECT_NEAR(dr_sim, dr, 0.05 * dr);
  // Overall: the textbook m ay h_cg / track plus the sideways shift of the rolled body's weight.
  const double total = (m * ay * v.cg_height_m + m * kGravity * h * phi) / v.track_front_m;
  EXPECT_NEAR(df_sim + dr_sim, total, 0.05 * total);
}

TEST(Simulator, FrictionBoundHoldsAtEverySampleOnEveryRoad) {
  for (const auto& info : BuiltinScenarios()) {
    for (const char* road : {"dry", "wet", "snow", "ice"}) {
      SimulationConfig cfg = CleanConfig(info.name, road);
      if (info.name == "circle") cfg.scenario_params["duration_s"] = 25.0;
      const Dataset ds = Simulate(cfg);
      for (int w = 0; w < kNumWheels; ++w) {
        const auto& fx = ds.Get(W("true_fx_", w));
        const auto& fy = ds.Get(W("true_fy_", w));
        const auto& fz = ds.Get(W("true_fz_", w));
        const auto& mu = ds.Get(W("true_mu_", w));
        for (std::size_t i = 0; i < ds.rows(); ++i) {
          ASSERT_TRUE(std::isfinite(fx[i]) && std::isfinite(fy[i])) << info.name << " " << road;
          ASSERT_LE(std::hypot(fx[i], fy[i]), mu[i] * fz[i] * (1 + 1e-7)) << info.name << " " << road << " row " << i;
        }
      }
    }
  }
}

TEST(Simulator, SeedChicaneOnDryRoadPeaksAtFourMetresPerSecondSquared) {
  const Dataset ds = Simulate(CleanConfig("chicane", "dry"));
  double peak_measured = 0, peak_true = 0;
  const auto& ay = ds.Get("ay");
  const auto& roll = ds.Get("true_roll");
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    peak_measured = std::max(peak_measured, std::abs(ay[i]));
    peak_true = std::max(peak_true, std::abs(ay[i] - kGravity * std::sin(roll[i])));
  }
  EXPECT_NEAR(peak_measured, 4.0, 0.5);
  EXPECT_NEAR(peak_true, 4.0, 0.5);
  EXPECT_EQ(ds.rows(), 4000u);  // 9.39 s at 426 Hz, as the seed's two windows
}

TEST(Simulator, OnIceTheCarStaysWithinTheFrictionCircle) {
  for (const char* scenario : {"chicane", "double_lane_change", "slalom", "circle"}) {
    SimulationConfig cfg = CleanConfig(scenario, "ice");
    if (std::string(scenario) == "circle") cfg.scenario_params["duration_s"] = 20.0;
    const Dataset ds = Simulate(cfg);
    const double mug = 0.05 * kGravity;
    const auto& ay = ds.Get("ay");
    const auto& ax = ds.Get("ax");
    const auto& roll = ds.Get("true_roll");
    double worst = 0;
    for (std::size_t i = 0; i < ds.rows(); ++i) {
      // The cg's acceleration is bounded by mu g (the loads sum to m g); the
      // accelerometer adds g sin(roll).
      const double a_cg = std::hypot(ax[i], ay[i] - kGravity * std::sin(roll[i]));
      ASSERT_LE(a_cg, mug * (1 + 1e-3) + 0.005) << scenario << " row " << i;  // drag adds a few mm/s^2
      worst = std::max(worst, std::abs(ay[i]) - kGravity * std::abs(std::sin(roll[i])));
    }
    EXPECT_LE(worst, mug * 1.001 + 0.005) << scenario;
    EXPECT_LT(std::abs(ds.Get("true_beta").back()), 0.5) << scenario << ": the car spun";
  }
}

TEST(Simulator, SameSeedSameBytesOtherSeedOtherBytes) {
  testing::TempDir dir;
  SimulationConfig cfg = CleanConfig("chicane", "snow");
  cfg.noise = true;
  cfg.scenario_params["duration_s"] = 2.0;
  WriteDataset(Simulate(cfg), dir / "a");
  WriteDataset(Simulate(cfg), dir / "b");
  cfg.seed = 2;
  WriteDataset(Simulate(cfg), dir / "c");
  EXPECT_EQ(testing::ReadText(dir / "a.csv"), testing::ReadText(dir / "b.csv"));
  EXPECT_EQ(testing::ReadText(dir / "a.json"), testing::ReadText(dir / "b.json"));
  EXPECT_NE(testing::ReadText(dir / "a.csv"), testing::ReadText(dir / "c.csv"));
}

TEST(Simulator, NoNoiseMeansMeasuredEqualsTruth) {
  const Dataset ds = Simulate(CleanConfig("slalom", "wet"));
  for (int w = 0; w < kNumWheels; ++w) {
    EXPECT_EQ(ds.Get(W("fy_", w)), ds.Get(W("true_fy_", w)));
    EXPECT_EQ(ds.Get(W("alpha_", w)), ds.Get(W("true_alpha_", w)));
  }
  EXPECT_EQ(ds.Get("vx"), ds.Get("true_vx"));
}

TEST(Simulator, NoiseHasTheDocumentedSpread) {
  SimulationConfig cfg = CleanConfig("straight");
  cfg.noise = true;
  const Dataset ds = Simulate(cfg);
  const SensorOptions s;
  const auto& yaw = ds.Get("yaw_rate");  // straight driving: the truth is zero
  double mean = MeanOver(yaw, 0, yaw.size()), var = 0;
  for (double y : yaw) var += (y - mean) * (y - mean);
  var /= static_cast<double>(yaw.size() - 1);
  EXPECT_NEAR(mean, s.yaw_rate.bias, 4 * s.yaw_rate.sigma / std::sqrt(static_cast<double>(yaw.size())));
  EXPECT_NEAR(std::sqrt(var), s.yaw_rate.sigma, 0.05 * s.yaw_rate.sigma);
}

TEST(Simulator, ConcatenatedRunsAreJoinedInTimeWithSegments) {
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("wet", "t"), ParseRoadState("snow", "t"), ParseRoadState("ice", "t")};
  cfg.mode = RoadMode::kConcat;
  const Dataset ds = Simulate(cfg);
  ASSERT_EQ(ds.rows(), 16000u);
  ASSERT_EQ(ds.meta.segments.size(), 4u);
  const auto& t = ds.Get("t");
  for (std::size_t i = 1; i < t.size(); ++i) ASSERT_GT(t[i], t[i - 1]);
  const double mus[] = {0.9, 0.6, 0.2, 0.05};
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(ds.meta.segments[k].mu, mus[k]);
    EXPECT_NEAR(ds.meta.segments[k].start_s, k * 4000 / 426.0, 1e-9);
    EXPECT_DOUBLE_EQ(ds.Get("true_mu_fl")[static_cast<std::size_t>(k) * 4000 + 10], mus[k]);
  }
}

TEST(Simulator, ContinuousDriveChangesRoadUnderFrontWheelsFirst) {
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("ice", "t")};
  cfg.mode = RoadMode::kContinuous;
  const Dataset ds = Simulate(cfg);
  ASSERT_EQ(ds.meta.segments.size(), 2u);
  auto first_ice = [&](const char* col) {
    const auto& mu = ds.Get(col);
    for (std::size_t i = 0; i < mu.size(); ++i)
      if (mu[i] == 0.05) return i;
    return mu.size();
  };
  const std::size_t front = first_ice("true_mu_fl"), rear = first_ice("true_mu_rl");
  ASSERT_LT(front, ds.rows());
  // The rear axle follows one wheelbase later: 2.6 m at 16.7 m/s is 0.156 s, 66 samples.
  EXPECT_NEAR(static_cast<double>(rear - front), 2.6 / (60 / 3.6) * 426, 3.0);
  // The segment boundary is where the cg crosses: between the axles.
  const double boundary = ds.meta.segments[1].start_s * 426.0;
  EXPECT_GT(boundary, static_cast<double>(front));
  EXPECT_LT(boundary, static_cast<double>(rear));
}

// The cg's odometer at each sample (the simulator integrates |v| with RK4;
// the rectangle rule at 426 Hz is within a few centimetres here).
std::vector<double> Odometer(const Dataset& ds) {
  const auto& vx = ds.Get("true_vx");
  const auto& vy = ds.Get("true_vy");
  std::vector<double> d(ds.rows(), 0.0);
  for (std::size_t i = 1; i < d.size(); ++i)
    d[i] = d[i - 1] + 0.5 * (std::hypot(vx[i - 1], vy[i - 1]) + std::hypot(vx[i], vy[i])) / 426.0;
  return d;
}

TEST(Simulator, StretchesChangeEachWheelsRoadAtTheirDistance) {
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.mode = RoadMode::kContinuous;
  cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("ice", "t"), ParseRoadState("wet", "t"), ParseRoadState("dry", "t")};
  cfg.road_start_m = {0.0, 200.0, 230.0, 400.0};
  cfg.mu_right = {0.9, 0.05, 0.2, 0.9};  // the wet stretch is a mu-split: snow on the right
  cfg.distance_m = 450.0;  // three runs of the chicane (156.5 m each)
  const Dataset ds = Simulate(cfg);
  const auto d = Odometer(ds);
  // The drive ends where asked: the last sample is within one sample's travel of 450 m.
  EXPECT_NEAR(d.back(), 450.0, 0.1);
  EXPECT_GT(ds.rows(), 2u * 4000u);  // more than two runs of the scenario
  const double a = cfg.vehicle.cg_to_front_axle_m, b = cfg.vehicle.cg_to_rear_axle_m;
  // First sample at or after `from` where the column holds `mu`.
  auto first = [&](const char* col, double mu, std::size_t from = 0) {
    const auto& m = ds.Get(col);
    for (std::size_t i = from; i < m.size(); ++i)
      if (m[i] == mu) return i;
    return m.size();
  };
  for (const char* side : {"l", "r"}) {
    const std::string f = std::string("true_mu_f") + side, r = std::string("true_mu_r") + side;
    const std::size_t f_ice = first(f.c_str(), 0.05), r_ice = first(r.c_str(), 0.05);
    ASSERT_LT(r_ice, ds.rows());
    // A wheel reaches the stretch when the cg is its axle's distance short of it.
    EXPECT_NEAR(d[f_ice] + a, 200.0, 0.1) << side;
    EXPECT_NEAR(d[r_ice] - b, 200.0, 0.1) << side;
    EXPECT_LT(f_ice, r_ice);  // front before rear
    EXPECT_LT(d[f_ice - 1] + a, 200.0);
    const double third = side[0] == 'l' ? 0.6 : 0.2;
    const std::size_t f3 = first(f.c_str(), third, f_ice), r3 = first(r.c_str(), third, r_ice);
    EXPECT_NEAR(d[f3] + a, 230.0, 0.1) << side;
    EXPECT_NEAR(d[r3] - b, 230.0, 0.1) << side;
    const std::size_t f4 = first(f.c_str(), 0.9, f3), r4 = first(r.c_str(), 0.9, r3);
    EXPECT_NEAR(d[f4] + a, 400.0, 0.1) << side;
    EXPECT_NEAR(d[r4] - b, 400.0, 0.1) << side;
  }
  // One segment per stretch, starting where the cg crosses; the mu-split has no single mu.
  ASSERT_EQ(ds.meta.segments.size(), 4u);
  const double starts[] = {0.0, 200.0, 230.0, 400.0};
  for (int k = 0; k < 4; ++k) {
    const auto i = static_cast<std::size_t>(std::llround(ds.meta.segments[k].start_s * 426.0));
    EXPECT_NEAR(d[i], starts[k], 0.1) << k;
    EXPECT_EQ(ds.meta.segments[k].road, cfg.roads[k].name);
  }
  EXPECT_DOUBLE_EQ(ds.meta.segments[1].mu, 0.05);
  EXPECT_TRUE(std::isnan(ds.meta.segments[2].mu));
  EXPECT_NEAR(ds.meta.segments[3].end_s, static_cast<double>(ds.rows() - 1) / 426.0, 1e-9);
  EXPECT_EQ(ds.meta.source["stretches"].size(), 4u);
  EXPECT_EQ(ds.meta.source["distance_m"], 450.0);

  // Without distance_m the drive is one run of the scenario past the last start.
  cfg.distance_m = 0.0;
  EXPECT_NEAR(Odometer(Simulate(cfg)).back(), 400.0 + 156.5, 0.1);
  // Bad layouts are input errors.
  cfg.road_start_m = {0.0, 200.0, 200.0, 400.0};
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg.road_start_m = {0.0, 200.0};
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg.road_start_m = {0.0, 200.0, 230.0, 400.0};
  cfg.mode = RoadMode::kConcat;
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg.mode = RoadMode::kContinuous;
  cfg.road_start_m.clear();
  cfg.distance_m = 300.0;  // a length without a layout
  EXPECT_THROW(Simulate(cfg), InputError);
}

TEST(Simulator, MuSplitRoadGivesEachSideItsFriction) {
  SimulationConfig cfg = CleanConfig("straight");
  cfg.mu_right = {0.2};
  cfg.scenario_params["duration_s"] = 1.0;
  const Dataset ds = Simulate(cfg);
  EXPECT_DOUBLE_EQ(ds.Get("true_mu_fl")[5], 0.9);
  EXPECT_DOUBLE_EQ(ds.Get("true_mu_rr")[5], 0.2);
  EXPECT_TRUE(std::isnan(ds.meta.segments[0].mu));  // no single friction for the segment
}

TEST(Simulator, DefaultPresetsReproduceTheDefaultRun) {
  // mf_default and midsize are today's defaults value for value: the same
  // signals; only the provenance names the presets.
  SimulationConfig base;
  base.scenario = "chicane";
  const Dataset a = Simulate(base);
  SimulationConfig cfg = base;
  SelectTire(cfg, "mf_default", "test");
  SelectVehicle(cfg, "midsize", "test");
  const Dataset b = Simulate(cfg);
  ASSERT_EQ(a.num_columns(), b.num_columns());
  for (std::size_t c = 0; c < a.num_columns(); ++c) EXPECT_EQ(a.column(c), b.column(c)) << a.names()[c];
  EXPECT_EQ(b.meta.source["tire_preset"], "mf_default");
  EXPECT_EQ(b.meta.source["vehicle_preset"], "midsize");
  EXPECT_FALSE(a.meta.source.contains("tire_preset"));
  EXPECT_FALSE(a.meta.source.contains("vehicle_preset"));
  EXPECT_FALSE(a.meta.source.contains("tire_params"));
}

TEST(Simulator, TrueMuIsTheTiresPeakAtItsLoad) {
  // A circle to the limit on a dry road: loads from a third to twice the static one.
  for (const char* tire : {"mf_load_sensitive", "brush_static_sliding", "tmeasy_car", "mf_peaky", "mf_early_bend"}) {
    SimulationConfig cfg = CleanConfig("circle");
    cfg.scenario_params["duration_s"] = 30.0;
    SelectTire(cfg, tire, "test");
    const Dataset ds = Simulate(cfg);
    EXPECT_DOUBLE_EQ(ds.meta.segments[0].mu, 0.9) << tire;  // segments keep the road's mu
    double peak_u = 0;
    for (int w = 0; w < kNumWheels; ++w) {
      const TireParams p = AxleTireParams(cfg, IsFront(w));
      const auto& mu = ds.Get(W("true_mu_", w));
      const auto& fz = ds.Get(W("true_fz_", w));
      const auto& fx = ds.Get(W("true_fx_", w));
      const auto& fy = ds.Get(W("true_fy_", w));
      for (std::size_t i = 0; i < ds.rows(); ++i) {
        double expected = 0.9;
        if (p.mu_load_sensitivity != 0.0) expected = 0.9 * std::clamp(1 - 0.1 * std::log2(fz[i] / p.nominal_load_n), 0.25, 1.5);
        if (std::string(tire) == "brush_static_sliding") expected = 0.9 * BrushTire_PeakOverStatic08;
        ASSERT_NEAR(mu[i], expected, 2e-8) << tire << " wheel " << w << " row " << i;  // 9 digits written
        ASSERT_LE(std::hypot(fx[i], fy[i]), mu[i] * fz[i] * (1 + 1e-7)) << tire << " row " << i;
        peak_u = std::max(peak_u, std::hypot(fx[i], fy[i]) / (mu[i] * fz[i]));
      }
    }
    // The circle drives deep into the nonlinear range (the early-bending tire
    // peaks near 30 deg, further than the understeering car gets).
    EXPECT_GT(peak_u, 0.85) << tire;
  }
}

TEST(Simulator, LoadSensitivePeakVariesAcrossWheelsInACorner) {
  SimulationConfig cfg = CleanConfig("circle");
  cfg.scenario_params = {{"start_speed_kmh", 50.0}, {"accel_mps2", 0.0}, {"duration_s", 10.0}};
  SelectTire(cfg, "mf_load_sensitive", "test");
  const Dataset ds = Simulate(cfg);
  const std::size_t i = ds.rows() - 1;
  // A left turn loads the right wheels: less friction there than on the left.
  EXPECT_LT(ds.Get("true_mu_fr")[i], 0.9);
  EXPECT_GT(ds.Get("true_mu_fl")[i], 0.9);
}

TEST(VehiclePresets, AreValidAndTheDefaultIsMidsize) {
  ASSERT_GE(VehiclePresets().size(), 4u);
  const VehiclePreset& def = VehiclePresets().front();
  EXPECT_EQ(def.name, "midsize");
  EXPECT_EQ(VehicleToJson(def.vehicle), VehicleToJson(VehicleParams{}));
  EXPECT_EQ(def.chassis.drive_share_front, ChassisParams{}.drive_share_front);
  EXPECT_EQ(def.chassis.wheel_inertia_kgm2, ChassisParams{}.wheel_inertia_kgm2);
  EXPECT_EQ(def.chassis.drag_area_m2, ChassisParams{}.drag_area_m2);
  EXPECT_EQ(def.chassis.brake_share_front, ChassisParams{}.brake_share_front);
  for (const auto& p : VehiclePresets()) {
    std::string err;
    EXPECT_TRUE(p.vehicle.IsValid(&err)) << p.name << ": " << err;
    EXPECT_FALSE(p.description.empty());
    double sum = 0;
    for (int w = 0; w < kNumWheels; ++w) sum += p.vehicle.static_load_n(w);
    EXPECT_NEAR(sum, p.vehicle.mass_kg * kGravity, 1e-9 * sum) << p.name;
    EXPECT_GE(p.chassis.drive_share_front, 0.0);
    EXPECT_LE(p.chassis.drive_share_front, 1.0);
    // Understeer: the front axle saturates first (positive understeer gradient).
    const VehicleParams& v = p.vehicle;
    EXPECT_GT(v.cg_to_rear_axle_m / v.cornering_stiffness_front_n_per_rad,
              v.cg_to_front_axle_m / v.cornering_stiffness_rear_n_per_rad) << p.name;
  }
  EXPECT_EQ(FindVehiclePreset("compact_fwd")->chassis.drive_share_front, 1.0);
  EXPECT_EQ(FindVehiclePreset("midsize_rwd")->chassis.drive_share_front, 0.0);
  EXPECT_GE(FindVehiclePreset("suv")->vehicle.cg_height_m, 0.7);
  EXPECT_THROW(GetVehiclePreset("van", "test"), InputError);
}

TEST(VehiclePresets, EachDrivesTheChicaneOnEveryRoad) {
  for (const auto& p : VehiclePresets()) {
    SimulationConfig cfg = CleanConfig("chicane");
    cfg.roads = {ParseRoadState("dry", "t"), ParseRoadState("snow", "t")};
    cfg.mode = RoadMode::kConcat;
    SelectVehicle(cfg, p.name, "test");
    const Dataset ds = Simulate(cfg);
    const double mg = p.vehicle.mass_kg * kGravity;
    double peak_ay = 0;
    for (std::size_t i = 0; i < ds.rows(); ++i) {
      double sum = 0;
      for (int w = 0; w < kNumWheels; ++w) sum += ds.Get(W("true_fz_", w))[i];
      ASSERT_NEAR(sum, mg, 1e-6 * mg) << p.name << " row " << i;
      peak_ay = std::max(peak_ay, std::abs(ds.Get("ay")[i]));
    }
    EXPECT_GT(peak_ay, 2.0) << p.name;
    EXPECT_LT(peak_ay, 6.0) << p.name;
    EXPECT_EQ(ds.meta.vehicle.mass_kg, p.vehicle.mass_kg);
    EXPECT_EQ(ds.meta.source["vehicle_preset"], p.name);
    // The speed is held (the drive reaches the road whichever axle it goes to).
    const auto& vx = ds.Get("true_vx");
    EXPECT_NEAR(vx[ds.rows() / 2 - 1], 60.0 / 3.6, 1.0) << p.name;
  }
}

TEST(VehiclePresets, DriveSplitPutsTheTorqueOnTheDrivenAxle) {
  const Scenario sc = BuildScenario("straight", {});
  for (double share : {1.0, 0.0, 0.4}) {
    ChassisParams chassis;
    chassis.drive_share_front = share;
    Driver driver(DriverOptions{}, VehicleParams{}, chassis, sc.path, [](double) { return 30.0; }, nullptr);
    VehicleState s;
    s.vx = 20.0;
    for (auto& w : s.omega) w = s.vx / VehicleParams{}.wheel_radius_m;
    const Controls u = driver.Update(s, 0.0, 1e-3);
    const double front = u.drive_nm[kFL] + u.drive_nm[kFR], rear = u.drive_nm[kRL] + u.drive_nm[kRR];
    ASSERT_GT(front + rear, 0.0);
    EXPECT_NEAR(front / (front + rear), share, 1e-12);
    EXPECT_EQ(u.drive_nm[kFL], u.drive_nm[kFR]);
  }
}

TEST(Simulator, BadOptionsAreInputErrors) {
  SimulationConfig cfg = CleanConfig("chicane");
  cfg.rate_hz = -1;
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg = CleanConfig("chicane");
  cfg.scenario_params["wavelength"] = 3;  // not a parameter of the chicane
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg = CleanConfig("chicane");
  cfg.roads.push_back(ParseRoadState("ice", "t"));  // two roads, single mode
  EXPECT_THROW(Simulate(cfg), InputError);
  EXPECT_THROW(ParseRoadState("mud", "--road"), InputError);
  EXPECT_THROW(ParseRoadState("0", "--road"), InputError);
  EXPECT_DOUBLE_EQ(ParseRoadState("0.35", "--road").mu, 0.35);
  cfg = CleanConfig("chicane");
  cfg.chassis.drive_share_front = 1.5;
  EXPECT_THROW(Simulate(cfg), InputError);
  cfg = CleanConfig("chicane");
  EXPECT_THROW(SelectTire(cfg, "slick", "--tire"), InputError);
  EXPECT_THROW(SelectVehicle(cfg, "van", "--vehicle"), InputError);
}

}  // namespace
}  // namespace mubench
