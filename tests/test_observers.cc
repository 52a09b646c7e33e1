// Observers (Doumiati et al. 2009): block-1 loads, EKF and UKF on the shared
// four-wheel model, against the simulator's truth with default sensor noise;
// consistency (NEES), covariance health over 1e5 steps, production sensors only,
// exact Jacobians against finite differences, and failures as statuses.
#include <cmath>
#include <iostream>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/observers/ekf.h"
#include "estimators/observers/filter_model.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/observers/linear_kf.h"
#include "estimators/observers/ukf.h"
#include "benchmarks/harness/observer_metrics.h"

namespace mubench {
namespace {

const Dataset& Sim(const std::string& scenario, const std::string& road) {
  static std::map<std::string, Dataset> cache;
  const std::string key = scenario + "/" + road;
  auto it = cache.find(key);
  if (it == cache.end()) {
    SimulationConfig cfg;
    cfg.scenario = scenario;
    cfg.roads = {ParseRoadState(road, "test")};
    it = cache.emplace(key, Simulate(cfg)).first;
  }
  return it->second;
}

const Dataset& Stitched() {
  static const Dataset ds = [] {
    SimulationConfig cfg;
    cfg.scenario = "chicane";
    cfg.roads.clear();
    for (const char* r : {"dry", "wet", "snow", "ice"}) cfg.roads.push_back(ParseRoadState(r, "test"));
    cfg.mode = RoadMode::kConcat;
    cfg.road_params = {{{"speed_kmh", 60}}, {{"speed_kmh", 60}}, {{"speed_kmh", 40}}, {{"speed_kmh", 30}}};
    return Simulate(cfg);
  }();
  return ds;
}

class Filters : public ::testing::TestWithParam<std::string> {};

TEST_P(Filters, AccuracyAgainstTheSimulatorTruth) {
  for (const char* scenario : {"chicane", "double_lane_change"})
    for (const char* road : {"dry", "snow"})
      for (bool production : {false, true}) {
        auto obs = CreateObserver(GetParam());
        const Dataset& ds = Sim(scenario, road);
        const ObserverAccuracy a = ScoreObserver(ds, RunObserver(*obs, ds, production));
        std::cout << fmt::format("[ {} ] {} {} {}: beta RMSE {:.3f} deg, axle Fy RMSE {:.1f} % of peak, Fz RMSE {:.2f} % of "
                                 "static, NEES in band {:.1f} %\n",
                                 GetParam(), scenario, road, production ? "production sensors" : "all sensors", a.beta_rmse_deg,
                                 a.axle_fy_rmse_pct, a.fz_rmse_pct, a.nees_inside_pct);
        EXPECT_LE(a.fz_rmse_pct, 3.0);
        EXPECT_EQ(a.reinitialisations, 0u) << "no re-initialisation on an unstitched run";
        // Measured 0.03-0.04 deg on dry, 0.10-0.17 on snow (mostly at the limit).
        EXPECT_LE(a.beta_rmse_deg, 0.3);
        // Measured 2-3 % on dry, 6-8 % on snow (sign changes of the front force
        // at the limit, where the yaw-rate noise sets the front/rear split).
        EXPECT_LE(a.axle_fy_rmse_pct, std::string(road) == "dry" ? 5.0 : 9.0);
        EXPECT_GE(a.nees_inside_pct, 90.0);
      }
}

TEST_P(Filters, BeatsTheLinearBaselineInTheNonlinearRange) {
  // DLC and slalom use 50-90 % of the grip for part of the run: there the
  // filter's tire model must give at most half the linear filter's error.
  for (const char* scenario : {"double_lane_change", "slalom"}) {
    const Dataset& ds = Sim(scenario, std::string(scenario) == "slalom" ? "wet" : "dry");
    auto lin = CreateObserver("linear_kf");
    auto obs = CreateObserver(GetParam());
    const ObserverAccuracy base = ScoreObserver(ds, RunObserver(*lin, ds));
    const ObserverAccuracy a = ScoreObserver(ds, RunObserver(*obs, ds));
    std::cout << fmt::format("[ {} ] {}: beta RMSE at 50-90 % grip {:.3f} deg (linear_kf {:.3f}); below 50 % {:.3f} (linear_kf {:.3f})\n",
                             GetParam(), scenario, a.nonlinear.rmse_deg, base.nonlinear.rmse_deg, a.linear.rmse_deg,
                             base.linear.rmse_deg);
    ASSERT_GT(a.nonlinear.samples, 200u);
    EXPECT_LE(a.nonlinear.rmse_deg, 0.3);
    EXPECT_LE(a.nonlinear.rmse_deg, 0.5 * base.nonlinear.rmse_deg);
    EXPECT_LE(a.linear.rmse_deg, std::max(base.linear.rmse_deg + 0.02, 1.1 * base.linear.rmse_deg));
  }
}

// The bias states (docs/observers.md, "Sensor biases"): on a country drive
// whose speed and curvature vary, constant offsets of the gyro, both
// accelerometers and the steering angle are found, and sideslip stays as
// good as without them.
TEST_P(Filters, LearnsConstantSensorBiases) {
  SimulationConfig cfg;
  cfg.scenario = "country_road";
  cfg.roads = {ParseRoadState("dry", "test")};
  cfg.scenario_params["duration_s"] = 150;
  cfg.sensors.yaw_rate.bias = 0.006;  // 0.34 deg/s
  cfg.sensors.ay.bias = -0.25;        // 1.5 deg of tilt
  cfg.sensors.ax.bias = 0.2;
  cfg.sensors.steer.bias = 0.002;     // road wheel: 1.8 deg at the steering wheel
  const Dataset ds = Simulate(cfg);
  auto obs = CreateObserver(GetParam());
  auto* f = dynamic_cast<FilterObserver*>(obs.get());
  ASSERT_NE(f, nullptr);
  const auto states = RunObserver(*obs, ds);
  const FVec& x = f->state();
  const ObserverAccuracy a = ScoreObserver(ds, states);
  std::cout << fmt::format("[ {} ] biases after 150 s: gyro {:.4f} rad/s (0.006), ay {:.3f} m/s^2 (-0.25), ax {:.3f} (0.2), "
                           "steer {:.4f} rad (0.002); beta RMSE {:.3f} deg, NEES in band {:.1f} %\n",
                           GetParam(), x(fx::kBr), x(fx::kBay), x(fx::kBax), x(fx::kBd), a.beta_rmse_deg, a.nees_inside_pct);
  // Seen through vx: the longitudinal bias. Through the yaw moment on the
  // straights: the steering offset.
  EXPECT_NEAR(x(fx::kBax), 0.2, 0.03);
  EXPECT_NEAR(x(fx::kBd), 0.002, 0.001);
  // Gyro and lateral accelerometer: in a steady turn ay_m - bay = vx (r_m - br),
  // so at one speed only bay - vx br is observable; the speed's variation
  // separates them slowly (measured after 150 s: gyro 0.0029 of 0.006, ay
  // -0.306 of -0.25). The combination at the drive's mean speed is found.
  const auto& vx = ds.Get("vx");
  double v = 0;
  for (double s : vx) v += s / static_cast<double>(vx.size());
  EXPECT_NEAR(x(fx::kBay) - v * x(fx::kBr), -0.25 - v * 0.006, 0.03) << "mean speed " << v;
  EXPECT_GT(x(fx::kBr), 0.0);  // the right sign, at least part of the way
  // What the biases are for: sideslip and consistency.
  EXPECT_LE(a.beta_rmse_deg, 0.1);
  EXPECT_GE(a.nees_inside_pct, 90.0);
}

TEST_P(Filters, SideslipIsObservableFromAWrongStart) {
  // Started 5 deg off, beta must come back within 0.5 deg inside 2 s: only a
  // tire model in the filter can pull it back (the accelerometer alone cannot).
  const Dataset& ds = Sim("chicane", "dry");
  auto obs = CreateObserver(GetParam());
  auto* f = dynamic_cast<FilterObserver*>(obs.get());
  ASSERT_NE(f, nullptr);
  obs->Reset(ds.meta.vehicle);
  const auto samples = SensorSamples(ds);
  const auto& beta = ds.Get("true_beta");
  const auto& t = ds.Get("t");
  const std::size_t start = 1000;  // in the first bend
  for (std::size_t i = 0; i < start; ++i) obs->Update(samples[i]);
  f->Perturb(fx::kVy, std::tan(5.0 * M_PI / 180) * f->state()(fx::kVx));
  // The perturbation is there: beta is about 5 deg off before the next step.
  const double off_deg = std::abs(std::atan2(f->state()(fx::kVy), f->state()(fx::kVx)) - beta[start - 1]) * 180 / M_PI;
  EXPECT_GT(off_deg, 4.5);
  double last_bad = t[start];
  for (std::size_t i = start; i < start + 2000; ++i) {
    const TireStates st = obs->Update(samples[i]);
    EXPECT_FALSE(st.reinitialised);
    if (std::abs(st.beta - beta[i]) * 180 / M_PI >= 0.5) last_bad = t[i];
  }
  std::cout << fmt::format("[ {} ] beta {:.1f} deg off, back within 0.5 deg {:.3f} s later\n", GetParam(), off_deg, last_bad - t[start]);
  EXPECT_LE(last_bad - t[start], 2.0);
}

TEST_P(Filters, RecoversFromAStitchedSpeedJump) {
  const Dataset& ds = Stitched();
  auto obs = CreateObserver(GetParam());
  const ObserverAccuracy a = ScoreObserver(ds, RunObserver(*obs, ds));
  std::cout << fmt::format("[ {} ] stitched 60/60/40/30 km/h: {} speed jumps, {} re-initialisations, worst recovery {:.2f} s, "
                           "beta RMSE {:.3f} deg\n",
                           GetParam(), a.speed_jumps, a.reinitialisations, a.worst_recovery_s, a.beta_rmse_deg);
  EXPECT_EQ(a.speed_jumps, 2u);
  EXPECT_EQ(a.reinitialisations, 2u) << "one per jump, none elsewhere";
  EXPECT_LE(a.worst_recovery_s, 2.0);
  EXPECT_LE(a.beta_rmse_deg, 0.3);
  // Without the monitor the filter still comes back (the tire model observes
  // beta), only more slowly.
  auto quiet = CreateObserver(GetParam(), {{"monitor", "false"}});
  const ObserverAccuracy b = ScoreObserver(ds, RunObserver(*quiet, ds));
  EXPECT_EQ(b.reinitialisations, 0u);
  EXPECT_LE(b.worst_recovery_s, 4.0);
}

TEST_P(Filters, VehicleDescriptionOffBySomePercent) {
  // Mass 10 % high, cornering stiffness 20 % low in the dataset: the stiffness
  // states absorb it; the linear filter cannot.
  SimulationConfig cfg;
  cfg.scenario = "double_lane_change";
  cfg.vehicle_mismatch.mass = 0.1;
  cfg.vehicle_mismatch.cornering_stiffness = -0.2;
  const Dataset ds = Simulate(cfg);
  auto obs = CreateObserver(GetParam());
  auto lin = CreateObserver("linear_kf");
  const ObserverAccuracy a = ScoreObserver(ds, RunObserver(*obs, ds));
  const ObserverAccuracy base = ScoreObserver(ds, RunObserver(*lin, ds));
  std::cout << fmt::format("[ {} ] mismatched vehicle: beta RMSE {:.3f} deg (linear_kf {:.3f})\n", GetParam(), a.beta_rmse_deg,
                           base.beta_rmse_deg);
  EXPECT_LE(a.beta_rmse_deg, 0.2);
  EXPECT_LT(a.beta_rmse_deg, base.beta_rmse_deg);
  EXPECT_EQ(a.reinitialisations, 0u);
}

TEST_P(Filters, CovarianceHealth) {
  // 1e5 steps: the covariance stays symmetric positive definite.
  auto obs = CreateObserver(GetParam());
  auto* f = dynamic_cast<FilterObserver*>(obs.get());
  ASSERT_NE(f, nullptr);
  const Dataset& ds = Sim("chicane", "dry");
  const auto samples = SensorSamples(ds);
  obs->Reset(ds.meta.vehicle);
  double t = 0;
  for (int k = 0; k < 100000; ++k) {
    SensorSample s = samples[k % samples.size()];
    s.t = (t += 1 / 426.0);
    const TireStates st = obs->Update(s);
    ASSERT_TRUE(st.ok) << st.message << " at step " << k;
    const FMat& P = f->covariance();
    ASSERT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
    ASSERT_EQ(Eigen::LLT<FMat>(P).info(), Eigen::Success) << "step " << k;
  }
}

TEST_P(Filters, NumericalTroubleIsAStatusAndTheFilterRecovers) {
  auto obs = CreateObserver(GetParam());
  const Dataset& ds = Sim("chicane", "dry");
  obs->Reset(ds.meta.vehicle);
  auto samples = SensorSamples(ds);
  for (std::size_t i = 0; i < 100; ++i) obs->Update(samples[i]);
  SensorSample bad = samples[100];
  bad.vx = 1e300;
  bad.yaw_rate = 1e300;
  const TireStates st = obs->Update(bad);
  EXPECT_FALSE(st.ok);
  EXPECT_FALSE(st.message.empty());
  TireStates last;
  for (std::size_t i = 101; i < 2000; ++i) last = obs->Update(samples[i]);
  EXPECT_TRUE(last.ok);
  EXPECT_NEAR(last.tires[kFL].fy_n, samples[1999].true_fy[kFL], 400.0);
}

INSTANTIATE_TEST_SUITE_P(Kalman, Filters, ::testing::Values("ekf", "ukf"), [](const auto& i) { return i.param; });

TEST(FilterModel, JacobiansMatchFiniteDifferences) {
  const VehicleParams v;
  for (const char* tire : {"brush", "dugoff"})
    for (double steer : {0.04, -0.02}) {
      TireModelOptions o;
      o.nominal_tire = tire;
      const FilterModel m(v, o);
      FilterInputs u;
      u.ax = 0.3;
      u.steer = steer;
      u.dt = 1 / 426.0;
      u.fz = {3900, 4600, 2900, 3300};
      FVec x;
      // Front tires partly sliding, rear in the bending range.
      x << 16.5, 0.2, 0.25, 2500, 1800, 0.9, 1.1, 0.8, 0.6, 0.003, -0.1, 0.05, 0.002;  // ..., and the four sensor biases
      const FMat F = m.F(x, u);
      const HMat H = m.H(x, u);
      for (int j = 0; j < fx::kN; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
        FVec xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        const FVec df = (m.f(xp, u) - m.f(xm, u)) / (2 * h);
        const MVec dh = (m.h(xp, u) - m.h(xm, u)) / (2 * h);
        for (int i = 0; i < fx::kN; ++i) EXPECT_NEAR(F(i, j), df(i), 1e-5 * (1 + std::abs(df(i)))) << tire << " F " << i << j;
        for (int i = 0; i < fx::kM; ++i) EXPECT_NEAR(H(i, j), dh(i), 1e-6 * (1 + std::abs(dh(i)))) << tire << " H " << i << j;
      }
    }
}

TEST(FilterModel, SideslipIsObservableAlongARun) {
  // Rank of the observability matrix of the linearised model [H; H F; ...]
  // along the chicane: with the tire model, vy is in the observable subspace
  // wherever the car is cornering (the component of e_vy outside the row space
  // is small); with the forces as free states it would not be.
  const Dataset& ds = Sim("chicane", "dry");
  auto obs = CreateObserver("ekf");
  auto* f = dynamic_cast<FilterObserver*>(obs.get());
  obs->Reset(ds.meta.vehicle);
  const auto samples = SensorSamples(ds);
  const FilterModel m(ds.meta.vehicle, TireModelOptions{});
  LoadTransfer lt;
  lt.Reset(ds.meta.vehicle);
  std::size_t checked = 0, observable = 0, with_biases = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    obs->Update(samples[i]);
    const LoadEstimate le = lt.Update(samples[i], 1 / 426.0);
    if (i < 400 || i % 200 != 0 || std::abs(samples[i].steer) < 0.01) continue;
    FilterInputs u;
    u.ax = samples[i].ax;
    u.steer = samples[i].steer;
    u.dt = 1 / 426.0;
    u.fz = le.fz;
    const FMat F = m.F(f->state(), u);
    const HMat H = m.H(f->state(), u);
    Eigen::Matrix<double, 3 * 12, fx::kN> O;
    FMat Fk = FMat::Identity();
    for (int k = 0; k < 12; ++k) {
      O.block<3, fx::kN>(3 * k, 0) = H * Fk;
      Fk = F * Fk;
    }
    // Scale columns to comparable units, then test e_vy against the row space.
    Eigen::Matrix<double, fx::kN, 1> scale;
    scale << 1, 0.1, 0.1, 1000, 1000, 0.1, 0.1, 0.1, 0.1, 0.005, 0.1, 0.1, 0.002;  // the biases at their typical size
    // With the biases known (their columns left out) and with them as states.
    auto vy_observable = [&](int columns) {
      const Eigen::MatrixXd Os = O.leftCols(columns) * scale.head(columns).asDiagonal();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(Os, Eigen::ComputeFullV);
      const auto& sv = svd.singularValues();
      int rank = 0;
      for (int k = 0; k < sv.size(); ++k) rank += sv(k) > 1e-9 * sv(0);
      const Eigen::MatrixXd V = svd.matrixV().leftCols(rank);
      Eigen::VectorXd e = Eigen::VectorXd::Zero(columns);
      e(fx::kVy) = 1;
      return (e - V * (V.transpose() * e)).norm() < 1e-3;
    };
    ++checked;
    observable += vy_observable(fx::kBr);
    with_biases += vy_observable(fx::kN);
  }
  // Over the 12 steps (28 ms) of this matrix a random-walk bias is a constant
  // that the accelerometer's and gyro's measurements cannot tell from vy: the
  // biases are separated over the drive (docs/observers.md, "Sensor biases"),
  // not at an instant. Measured: 0 of 12 instants with them as states.
  std::cout << fmt::format("vy observable at {} of {} cornering instants of the chicane with the biases known, {} with them as states\n",
                           observable, checked, with_biases);
  ASSERT_GT(checked, 5u);
  EXPECT_EQ(observable, checked);
}

TEST(LinearKf, MatchesTheClosedFormSteadyStateOnACircle) {
  // Steady cornering of the linear single-track model: with vx, r and delta
  // constant, vy' = r' = 0 gives vy in closed form, and the filter fed with
  // the model's own ay and r converges to it.
  VehicleParams v;
  const double vx = 15, radius = 60, r = vx / radius;
  const double m = v.mass_kg, a = v.cg_to_front_axle_m, b = v.cg_to_rear_axle_m, L = a + b;
  const double cf = 2 * v.cornering_stiffness_front_n_per_rad, cr = 2 * v.cornering_stiffness_rear_n_per_rad;
  // Moment balance a Fyf = b Fyr and Fyf + Fyr = m r vx give the axle forces,
  // then alpha_r = Fyr / cr = -(vy - b r)/vx gives vy and alpha_f gives delta.
  const double fyf = m * r * vx * b / L, fyr = m * r * vx * a / L;
  const double vy = b * r - vx * fyr / cr;
  const double delta = fyf / cf + (vy + a * r) / vx;
  // The accelerometer reads ay_cg + g sin(phi), with the steady roll angle of
  // block 1's roll model, phi = m ay_m (h - h_rc) / K.
  const double k_roll = v.roll_stiffness_front_nm_per_rad + v.roll_stiffness_rear_nm_per_rad;
  double ay_m = r * vx;
  for (int it = 0; it < 50; ++it) ay_m = r * vx + kGravity * std::sin(m * ay_m * (v.cg_height_m - v.roll_axis_height_m) / k_roll);
  LinearKfObserver obs{LinearKfOptions{}};
  obs.Reset(v);
  TireStates st;
  for (int k = 0; k < 4000; ++k) {
    SensorSample s;
    s.t = k / 426.0;
    s.vx = vx;
    s.steer = delta;
    s.yaw_rate = r;
    s.ay = ay_m;
    s.ax = 0;
    st = obs.Update(s);
  }
  EXPECT_NEAR(obs.state()(1), r, 1e-3);
  EXPECT_NEAR(st.beta, std::atan2(vy, vx), 0.003);
  EXPECT_NEAR(st.tires[kFL].fy_n + st.tires[kFR].fy_n + st.tires[kRL].fy_n + st.tires[kRR].fy_n, m * r * vx, 0.03 * m * r * vx);
}

TEST(ColumnObservers, ReturnTheDatasetColumns) {
  const Dataset& ds = Sim("chicane", "wet");
  const auto truth = RunObserver(*CreateObserver("truth"), ds);
  const auto measured = RunObserver(*CreateObserver("measured"), ds);
  EXPECT_EQ(truth[1000].tires[kRR].fy_n, ds.Get("true_fy_rr")[1000]);
  EXPECT_EQ(measured[1000].tires[kFL].alpha_rad, ds.Get("alpha_fl")[1000]);
  EXPECT_THROW(CreateObserver("magic"), InputError);
  EXPECT_THROW(CreateObserver("ekf", {{"q_vx", "-1"}}), InputError);
  EXPECT_THROW(CreateObserver("truth", {{"q_vx", "1"}}), InputError);
}

}  // namespace
}  // namespace mubench
