// The observers' accuracy table of docs/observers.md, regenerated from scratch:
// every run simulated in memory, each observer scored against the truth
// (benchmarks/harness/observer_metrics.h), then `lm` and `exact` fed by the
// observers on the stitched chicane. Prints Markdown on stdout.
//   observer_table [FOLDER]   the whole table, with the real log of FOLDER
//                             (default data/real/mbds-race-20140222)
//   observer_table --quick    two runs (the CTest smoke test)
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "benchmarks/harness/observer_metrics.h"
#include "core/force_source.h"
#include "datasets/import_map.h"
#include "datasets/log_import.h"
#include "datasets/shipped_maps.h"
#include "datasets/simulator.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

struct Run {
  std::string label;
  SimulationConfig cfg;
};

SimulationConfig Config(const std::string& scenario, std::vector<std::string> roads, RoadMode mode, const std::string& tire) {
  SimulationConfig c;
  c.scenario = scenario;
  c.roads.clear();
  for (const auto& r : roads) c.roads.push_back(ParseRoadState(r, "observer_table"));
  c.mode = mode;
  c.tire_model = tire;
  return c;
}

std::vector<Run> Runs(bool quick) {
  std::vector<Run> runs;
  const std::vector<std::string> tires = quick ? std::vector<std::string>{"magic_formula"}
                                               : std::vector<std::string>{"magic_formula", "brush", "dugoff"};
  for (const auto& tire : tires)
    for (int mismatch = 0; mismatch <= (tire == "magic_formula" && !quick ? 1 : 0); ++mismatch) {
      auto add = [&](const std::string& label, SimulationConfig c) {
        if (mismatch) {
          c.vehicle_mismatch.mass = 0.10;
          c.vehicle_mismatch.cornering_stiffness = -0.20;
        }
        runs.push_back({fmt::format("{}{}, {}", tire, mismatch ? " + mismatch" : "", label), c});
      };
      add("chicane dry", Config("chicane", {"dry"}, RoadMode::kSingle, tire));
      auto stitched = Config("chicane", {"dry", "wet", "snow", "ice"}, RoadMode::kConcat, tire);
      stitched.road_params = {{{"speed_kmh", 60}}, {{"speed_kmh", 60}}, {{"speed_kmh", 40}}, {{"speed_kmh", 30}}};
      add("chicane 4 roads at 60/60/40/30 km/h", stitched);
      if (quick) continue;
      add("chicane snow", Config("chicane", {"snow"}, RoadMode::kSingle, tire));
      add("double lane change dry", Config("double_lane_change", {"dry"}, RoadMode::kSingle, tire));
      add("slalom wet", Config("slalom", {"wet"}, RoadMode::kSingle, tire));
      add("sine steer dry", Config("sine_steer", {"dry"}, RoadMode::kSingle, tire));
      add("circle wet, ramp to the limit", Config("circle", {"wet"}, RoadMode::kSingle, tire));
      auto country = Config("country_road", {"dry", "wet", "dry", "wet"}, RoadMode::kContinuous, tire);
      country.scenario_params["duration_s"] = 150;
      country.sensors = SensorOptions::Realistic();
      country.noise_profile = "realistic";
      add("10 min country road, 4 roads, drifting biases", country);
      auto country3 = country;
      for (const auto& name : SensorOptions::Names()) country3.sensors.Find(name)->drift *= 3.0;
      country3.noise_profile = "realistic (drift x3)";
      add("10 min country road, 4 roads, drifting biases x3", country3);
    }
  return runs;
}

std::string F(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }

void Row(const std::string& label, const Dataset& ds) {
  for (const char* name : {"linear_kf", "ekf", "ukf"}) {
    auto obs = CreateObserver(name);
    const ObserverAccuracy a = ScoreObserver(ds, RunObserver(*obs, ds));
    std::cout << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", label, name, F(a.beta_rmse_deg, 3),
                             F(a.linear.rmse_deg, 3), F(a.nonlinear.rmse_deg, 3), F(a.limit.rmse_deg, 3), F(a.beta_max_drift_deg, 3),
                             F(a.axle_fy_rmse_pct, 1), F(a.split_rmse_pct, 1), F(a.fz_rmse_pct, 2), F(a.nees_inside_pct, 1),
                             a.reinitialisations, F(a.worst_recovery_s, 2));
  }
  std::cout.flush();
}

void ObserverTable(bool quick, const std::string& real) {
  std::cout << "| run | observer | beta RMSE (deg) | <50 % grip | 50-90 % | >90 % | 10-s drift (deg) | axle Fy (% peak) | "
               "split (% peak) | Fz (% static) | NEES in band (%) | reinit | recovery (s) |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& r : Runs(quick)) Row(r.label, Simulate(r.cfg));
  // The real race-car log (data/real/, docs/observers.md), through the
  // project's import path; without the folder (run elsewhere) the row is left out.
  std::error_code ec;
  if (!quick && std::filesystem::is_directory(real, ec)) {
    const ImportMap map = ParseImportMap(FindShippedMap("mbds"), "maps/mbds.yaml");
    Row("real race-car log (mbds-race-20140222)", ImportLog(map, real, ImportOptions{}));
  } else if (!quick) {
    std::cout << "| real race-car log: " << real << " not found | | | | | | | | | | | | |\n";
  }
}

// lm and exact on observer forces over the stitched chicane: confident wrong
// numbers outside the first window after each road change, and the mean error
// where the window saw the tire past 80 % of its grip.
void EndToEnd(const std::string& tire) {
  auto cfg = Config("chicane", {"dry", "wet", "snow", "ice"}, RoadMode::kConcat, tire);
  cfg.road_params = {{{"speed_kmh", 60}}, {{"speed_kmh", 60}}, {{"speed_kmh", 40}}, {{"speed_kmh", 30}}};
  const Dataset ds = Simulate(cfg);
  const auto& t = ds.Get("t");
  std::cout << fmt::format("\n{} truth, chicane dry/wet/snow/ice at 60/60/40/30 km/h, windows of 2000 samples:\n\n", tire)
            << "| estimator | forces | wheel | converged samples | > 0.15 off (outside the first window after a change) | "
               "mean abs error of the fits whose window passed 80 % grip (against the window's road) | such fits |\n|---|---|---|---|---|---|---|\n";
  for (const char* forces : {"truth", "linear_kf", "ekf", "ukf"}) {
    auto obs = CreateObserver(forces);
    const auto states = RunObserver(*obs, ds);
    for (int w : {kFL, kRL}) {
      const auto samples = TireSamplesFromStates(ds, states, w);
      const auto mu = TrueMu(ds, w);
      const auto& fy = ds.Get("true_fy_" + std::string(kWheelNames[w]));
      const auto& fz = ds.Get("true_fz_" + std::string(kWheelNames[w]));
      std::vector<double> use(ds.rows());
      for (std::size_t i = 0; i < ds.rows(); ++i) use[i] = std::abs(fy[i]) / (mu[i] * fz[i]);
      for (const char* est : {"lm", "exact"}) {
        auto e = CreateEstimator(est);
        std::size_t converged = 0, wrong = 0, n80 = 0;
        double err80 = 0;
        for (std::size_t i = 0; i < samples.size(); ++i) {
          const MuEstimate m = e->Update(samples[i]);
          if (m.status != MuStatus::kConverged || !m.mu) continue;
          ++converged;
          bool near_change = false;
          for (const auto& seg : ds.meta.segments)
            near_change = near_change || (t[i] >= seg.start_s && t[i] < seg.start_s + 2000 / ds.meta.sample_rate_hz.value_or(426.0));
          const double err = std::abs(*m.mu - mu[i]);
          if (!near_change && err > 0.15) ++wrong;
          if (m.fresh) {
            // A fit is judged against the road under most of its window (its
            // last sample may already be on the next road).
            const std::size_t from = i >= 1999 ? i - 1999 : 0;
            std::vector<double> window_mu(mu.begin() + static_cast<long>(from), mu.begin() + static_cast<long>(i) + 1);
            std::nth_element(window_mu.begin(), window_mu.begin() + static_cast<long>(window_mu.size() / 2), window_mu.end());
            double peak = 0;
            for (std::size_t k = from; k <= i; ++k) peak = std::max(peak, use[k]);
            if (peak > 0.8) {
              err80 += std::abs(*m.mu - window_mu[window_mu.size() / 2]);
              ++n80;
            }
          }
        }
        std::cout << fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", est, forces, kWheelNames[w], converged, wrong,
                                 n80 ? F(err80 / n80, 3) : "-", n80);
      }
    }
  }
}

}  // namespace
}  // namespace mubench

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  // observer_table [--quick | REAL_LOG_FOLDER] (default data/real/mbds-race-20140222, from the repository's root)
  const std::string real = argc > 1 && !quick ? argv[1] : "data/real/mbds-race-20140222";
  try {
    mubench::ObserverTable(quick, real);
    mubench::EndToEnd("magic_formula");
    if (!quick) mubench::EndToEnd("brush");
  } catch (const std::exception& e) {
    std::cerr << "observer_table: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
