#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "datasets/scenario.h"
#include "datasets/scenario_file.h"
#include "datasets/simulator.h"

namespace mubench::cli {

namespace {

struct SimulateArgs {
  std::string scenario = "chicane";
  std::string road;
  std::string out;
  std::string seed = "1";
  double rate = 426.0;
  std::string noise;
  std::string tire;
  std::string vehicle;
  bool concat = false, continuous = false;
  std::vector<std::string> sets, mismatch;
  std::vector<std::string> argv;
};

}  // namespace

Action AddSimulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  app.add_option("--scenario", a->scenario, "Built-in scenario name (mubench list) or a scenario FILE.yaml")->capture_default_str();
  app.add_option("--road", a->road, "dry, wet, snow, ice or a friction coefficient; several comma-separated with --concat or --continuous (default dry, or the file's roads)");
  app.add_option("--out", a->out, "Output stem DIR/NAME: writes DIR/NAME.csv and DIR/NAME.json")->required();
  auto* seed = app.add_option("--seed", a->seed, "Seed of the sensor noise")->capture_default_str();
  auto* rate = app.add_option("--rate", a->rate, "Output sample rate (Hz); the integrator runs at the smallest multiple of it >= 1 kHz")
                   ->capture_default_str();
  app.add_option("--noise", a->noise,
                 "Sensor noise: default (production ESC cluster, docs/simulator.md), realistic (plus larger and drifting "
                 "inertial biases and a steering offset) or none")
      ->check(CLI::IsMember({"default", "realistic", "none"}));
  app.add_option("--vehicle-mismatch", a->mismatch,
                 "KEY=VALUE: write a vehicle description off from the simulated car by a relative VALUE; keys mass, "
                 "cornering_stiffness, cg_position (repeatable)");
  app.add_option("--tire", a->tire,
                 "Tire truth: a preset (mf_default, mf_early_bend, mf_peaky, mf_load_sensitive, tmeasy_car, "
                 "brush_static_sliding; mubench list) or a family (magic_formula (default), tmeasy, dugoff, brush)");
  app.add_option("--vehicle", a->vehicle,
                 "Vehicle preset: midsize (default), compact_fwd, midsize_rwd or suv (mubench list); a scenario "
                 "file's vehicle: and chassis: keys refine it");
  auto* concat = app.add_flag("--concat", a->concat, "One run per road, concatenated in time (the seed's protocol)");
  app.add_flag("--continuous", a->continuous, "One drive whose road changes under the car at equal distances")->excludes(concat);
  app.add_option("--set", a->sets,
                 "Scenario parameter KEY=VALUE (repeatable; mubench list --json shows them); with --concat, "
                 "KEY=V1,V2,... gives one value per road (e.g. speed_kmh=60,60,40,30)");
  return [a, seed, rate] {
    SimulationConfig cfg;
    const bool from_file = a->scenario.size() > 5 &&
                           (a->scenario.ends_with(".yaml") || a->scenario.ends_with(".yml"));
    if (from_file) {
      cfg = LoadSimulationFile(a->scenario, a->vehicle);
    } else {
      if (!a->vehicle.empty()) SelectVehicle(cfg, a->vehicle, "--vehicle");
      cfg.scenario = a->scenario;
      if (!FindScenario(cfg.scenario)) BuildScenario(cfg.scenario, {});  // throws, listing the valid names
    }
    if (!a->road.empty()) {
      cfg.roads.clear();
      for (const auto& r : SplitComma(a->road)) cfg.roads.push_back(ParseRoadState(r, "--road"));
      cfg.mu_right.clear();
      cfg.road_start_m.clear();  // --road replaces the file's road layout too
      cfg.distance_m = 0.0;
      cfg.mode = RoadMode::kSingle;
    }
    if (a->concat) cfg.mode = RoadMode::kConcat;
    if (a->continuous) cfg.mode = RoadMode::kContinuous;
    if (cfg.roads.size() > 1 && cfg.mode == RoadMode::kSingle)
      throw InputError(fmt::format("--road: {} roads given; add --concat or --continuous", cfg.roads.size()));
    if (!seed->empty() || !from_file) cfg.seed = ParseWholeNumber(a->seed, "--seed");
    if (!rate->empty() || !from_file) cfg.rate_hz = a->rate;
    if (!(cfg.rate_hz > 0.0)) throw InputError(fmt::format("--rate: expected a positive number, found {}", cfg.rate_hz));
    if (!a->noise.empty()) {
      cfg.noise = a->noise != "none";
      if (a->noise != "none") {
        cfg.sensors = SensorOptions::Profile(a->noise, "--noise");
        cfg.noise_profile = a->noise;
      }
    }
    for (const auto& s : a->mismatch) {
      auto [k, v] = SplitKeyValue(s, "--vehicle-mismatch");
      cfg.vehicle_mismatch.Set(k, ParseNumber(v, "--vehicle-mismatch " + k), "--vehicle-mismatch");
    }
    if (!a->tire.empty()) SelectTire(cfg, a->tire, "--tire");
    for (const auto& s : a->sets) {
      auto [k, v] = SplitKeyValue(s, "--set");
      const auto values = SplitComma(v);
      if (values.size() > 1) {
        if (cfg.mode != RoadMode::kConcat || values.size() != cfg.roads.size())
          throw InputError(fmt::format("--set {}: {} values need --concat and one road each ({} roads)", k, values.size(),
                                       cfg.roads.size()));
        cfg.road_params.resize(cfg.roads.size());
        for (std::size_t i = 0; i < values.size(); ++i) cfg.road_params[i][k] = ParseNumber(values[i], "--set " + k);
      } else {
        cfg.scenario_params[k] = ParseNumber(v, "--set " + k);
      }
    }
    const std::string stem = StemOf(a->out);
    if (cfg.name.empty()) cfg.name = std::filesystem::path(stem).filename().string();
    std::string cmd = "mubench simulate";
    cmd += " --scenario " + a->scenario;
    if (!a->road.empty()) cmd += " --road " + a->road;
    if (a->concat) cmd += " --concat";
    if (a->continuous) cmd += " --continuous";
    cmd += fmt::format(" --seed {} --rate {}", cfg.seed, cfg.rate_hz);
    cmd += std::string(" --noise ") + (cfg.noise ? cfg.noise_profile : "none");
    for (const auto& s : a->mismatch) cmd += " --vehicle-mismatch " + s;
    cmd += " --tire " + (cfg.tire_preset.empty() ? cfg.tire_model : cfg.tire_preset);
    if (!cfg.vehicle_preset.empty()) cmd += " --vehicle " + cfg.vehicle_preset;
    for (const auto& s : a->sets) cmd += " --set " + s;
    cfg.generator = cmd;
    const Dataset ds = Simulate(cfg);
    WriteDataset(ds, stem);
    std::cerr << fmt::format("wrote {}.csv and {}.json ({} samples, {:.2f} s)\n", stem, stem, ds.rows(),
                             ds.rows() / cfg.rate_hz);
    return 0;
  };
}

}  // namespace mubench::cli
