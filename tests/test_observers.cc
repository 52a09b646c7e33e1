// Observers (Doumiati et al. 2009): block-1 loads, EKF and UKF on the shared
// four-wheel model, against the simulator's truth with default sensor noise;
// consistency (NEES), covariance health over 1e5 steps, production sensors only,
// exact Jacobians against finite differences, and failures as statuses.
#include <cmath>
#include <iostream>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/observers/ekf.h"
#include "estimators/observers/filter_model.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/observers/ukf.h"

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

struct Accuracy {
  double fy_pct = 0, fz_pct = 0, beta_deg = 0;  // worst tire
};

Accuracy Measure(const Dataset& ds, const std::vector<TireStates>& st) {
  Accuracy a;
  const auto& beta = ds.Get("true_beta");
  double eb = 0;
  for (std::size_t i = 0; i < st.size(); ++i) eb += std::pow(st[i].beta - beta[i], 2);
  a.beta_deg = std::sqrt(eb / st.size()) * 180 / M_PI;
  for (int w = 0; w < kNumWheels; ++w) {
    const std::string sw(kWheelNames[w]);
    const auto& fy = ds.Get("true_fy_" + sw);
    const auto& fz = ds.Get("true_fz_" + sw);
    double ey = 0, ez = 0, peak = 0;
    for (std::size_t i = 0; i < st.size(); ++i) {
      ey += std::pow(st[i].tires[w].fy_n - fy[i], 2);
      ez += std::pow(st[i].tires[w].fz_n - fz[i], 2);
      peak = std::max(peak, std::abs(fy[i]));
    }
    a.fy_pct = std::max(a.fy_pct, 100 * std::sqrt(ey / st.size()) / peak);
    a.fz_pct = std::max(a.fz_pct, 100 * std::sqrt(ez / st.size()) / ds.meta.vehicle.static_load_n(w));
  }
  return a;
}

class Filters : public ::testing::TestWithParam<std::string> {};

TEST_P(Filters, AccuracyAgainstTheSimulatorTruth) {
  for (const char* scenario : {"chicane", "double_lane_change"})
    for (const char* road : {"dry", "snow"})
      for (bool production : {false, true}) {
        auto obs = CreateObserver(GetParam());
        const Dataset& ds = Sim(scenario, road);
        const Accuracy a = Measure(ds, RunObserver(*obs, ds, production));
        std::cout << fmt::format("[ {} ] {} {} {}: Fy RMSE {:.1f} % of peak, Fz RMSE {:.2f} % of static, beta RMSE {:.3f} deg\n",
                                 GetParam(), scenario, road, production ? "production sensors" : "all sensors", a.fy_pct,
                                 a.fz_pct, a.beta_deg);
        EXPECT_LE(a.fz_pct, 3.0);
        EXPECT_LE(a.beta_deg, 0.3);
        // The 5 % goal holds on dry roads; on snow the forces are half as large
        // and the accelerometer's bias (0.03 m/s^2, unobservable here) and the
        // left/right split weigh twice as much: measured 7-10 %, guarded at 12 %.
        EXPECT_LE(a.fy_pct, std::string(road) == "dry" ? 5.0 : 12.0);
      }
}

TEST_P(Filters, ConsistencyAndCovarianceHealth) {
  // NEES of [vx, vy, front axle force, rear axle force] against the truth.
  auto obs = CreateObserver(GetParam());
  auto* f = dynamic_cast<FilterObserver*>(obs.get());
  ASSERT_NE(f, nullptr);
  const Dataset& ds = Sim("chicane", "dry");
  obs->Reset(ds.meta.vehicle);
  const auto samples = SensorSamples(ds);
  const auto& vx = ds.Get("true_vx");
  const auto& vy = ds.Get("true_vy");
  std::size_t inside = 0, below = 0, n = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    obs->Update(samples[i]);
    if (i < 200) continue;  // after the start-up transient (0.5 s)
    Eigen::Vector4d e(f->state()(fx::kVx) - vx[i], f->state()(fx::kVy) - vy[i],
                      f->state()(fx::kFyf) - (samples[i].true_fy[kFL] + samples[i].true_fy[kFR]),
                      f->state()(fx::kFyr) - (samples[i].true_fy[kRL] + samples[i].true_fy[kRR]));
    const std::array<int, 4> idx = {fx::kVx, fx::kVy, fx::kFyf, fx::kFyr};
    Eigen::Matrix4d p;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p(r, c) = f->covariance()(idx[r], idx[c]);
    const double nees = e.dot(p.ldlt().solve(e));
    inside += nees >= 0.484 && nees <= 11.14;  // chi-square, 4 dof, 2.5 % and 97.5 %
    below += nees < 0.484;
    ++n;
  }
  const double share = static_cast<double>(inside) / n;
  std::cout << fmt::format("[ {} ] NEES inside the chi-square 95 % band: {:.1f} % of {} steps ({:.1f} % below, {:.1f} % above)\n",
                           GetParam(), 100 * share, n, 100.0 * below / n, 100.0 * (n - inside - below) / n);
  ::testing::Test::RecordProperty("nees_inside_band", share);
  EXPECT_GT(share, 0.6);  // measured 77 % (the rest below the band: the filter is slightly cautious)

  // 1e5 steps: the covariance stays symmetric positive definite.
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
  for (bool mu_mode : {false, true}) {
    const FilterModel m(v, TireModelOptions{});
    FilterInputs u;
    u.ax = 0.3;
    u.steer = 0.04;
    u.dt = 1 / 426.0;
    u.fz = {3900, 4600, 2900, 3300};
    FVec x;
    x << 16.5, 0.2, 0.25, mu_mode ? 6000 : 2500, mu_mode ? 4000 : 1800, 0.9, 1.1, 0.8, 0.6;
    const FMat F = m.F(x, u);
    const HMat H = m.H(x, u);
    for (int j = 0; j < fx::kN; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      FVec xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const FVec df = (m.f(xp, u) - m.f(xm, u)) / (2 * h);
      const MVec dh = (m.h(xp, u) - m.h(xm, u)) / (2 * h);
      for (int i = 0; i < fx::kN; ++i) EXPECT_NEAR(F(i, j), df(i), 1e-6 * (1 + std::abs(df(i)))) << mu_mode << " F " << i << j;
      for (int i = 0; i < fx::kM; ++i) EXPECT_NEAR(H(i, j), dh(i), 1e-6 * (1 + std::abs(dh(i)))) << mu_mode << " H " << i << j;
    }
  }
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
