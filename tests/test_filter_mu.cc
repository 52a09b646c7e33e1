// ekf_mu and ukf_mu: mu as a filter state. Near the limit (snow) they estimate
// mu; on a dry road below the limit they never give a confident wrong number.
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/force_source.h"
#include "core/sensor_sample.h"
#include "datasets/simulator.h"
#include "estimators/filter_mu.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

class FilterMu : public ::testing::TestWithParam<std::string> {};

TEST_P(FilterMu, EstimatesNearTheLimitAndAbstainsBelowIt) {
  for (const char* road : {"snow", "dry"}) {
    SimulationConfig cfg;
    cfg.roads = {ParseRoadState(road, "test")};
    const Dataset ds = Simulate(cfg);
    auto est = CreateVehicleEstimator(GetParam());
    est->Reset(ds.meta.vehicle);
    const auto sensors = SensorSamples(ds);
    const double truth = cfg.roads[0].mu;
    int converged = 0, wrong = 0;
    double err_sum = 0;
    for (const auto& s : sensors) {
      const auto all = est->Update(s);
      for (int w = 0; w < kNumWheels; ++w) {
        const MuEstimate& e = all[w];
        if (e.mu) {
          ASSERT_TRUE(std::isfinite(*e.mu));
          ++converged;
          err_sum += std::abs(*e.mu - truth);
          wrong += std::abs(*e.mu - truth) > 0.15;
        }
        if (e.mu_lower) {
          EXPECT_LE(*e.mu_lower, truth + 1e-9);
        }
      }
    }
    std::cout << fmt::format("[ {} ] {}: {} converged wheel-samples of {}, mean |error| {:.3f}, {} with error > 0.15\n", GetParam(),
                             road, converged, 4 * sensors.size(), converged ? err_sum / converged : 0.0, wrong);
    if (std::string(road) == "dry") {
      EXPECT_EQ(wrong, 0);
    } else {
      EXPECT_GT(converged, 0);
      EXPECT_LT(err_sum / std::max(converged, 1), 0.07);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Joint, FilterMu, ::testing::Values("ekf_mu", "ukf_mu"), [](const auto& i) { return i.param; });

}  // namespace
}  // namespace mubench
