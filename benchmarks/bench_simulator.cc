// Simulator speed: simulated seconds per second of CPU time (the counter
// sim_s_per_wall_s, a multiple of real time), at the default configuration
// (426 Hz output, 1278 Hz internal) and at exactly 1 kHz internal; the physics
// alone, the simulation with its dataset written (CSV + JSON), and one tire
// evaluation per family.
#include <benchmark/benchmark.h>

#include "benchmarks/bench_main.h"
#include <filesystem>
#include <string>

#include "core/dataset_io.h"
#include "core/tire_presets.h"
#include "datasets/scenario.h"
#include "datasets/simulator.h"

namespace mubench {
namespace {

void Run(benchmark::State& state, double rate_hz, double min_internal_hz, const char* scenario) {
  SimulationConfig cfg;
  cfg.scenario = scenario;
  cfg.rate_hz = rate_hz;
  cfg.min_internal_rate_hz = min_internal_hz;
  double simulated = 0;
  for (auto _ : state) {
    const Dataset ds = Simulate(cfg);
    benchmark::DoNotOptimize(ds.rows());
    simulated += static_cast<double>(ds.rows()) / rate_hz;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_SimulateChicaneDefault(benchmark::State& state) { Run(state, 426.0, 1000.0, "chicane"); }
void BM_SimulateChicane1kHz(benchmark::State& state) { Run(state, 1000.0, 1000.0, "chicane"); }
void BM_SimulateCircle1kHz(benchmark::State& state) { Run(state, 1000.0, 1000.0, "circle"); }

// The physics alone (driver + RK4 step of the vehicle with four Magic Formula
// tires), without sensors and recording: 1000 steps of 1 ms per iteration.
void BM_PhysicsOnly1kHz(benchmark::State& state) {
  SimulationConfig cfg;
  const auto tf = CreateTireModel(cfg.tire_model, AxleTireParams(cfg, true));
  const auto tr = CreateTireModel(cfg.tire_model, AxleTireParams(cfg, false));
  const Road road = Road::Uniform({"dry", 0.9});
  const Scenario sc = BuildScenario("chicane", {}, 1000);
  VehicleModel model(cfg.vehicle, cfg.chassis, *tf, *tr, road);
  Driver driver(cfg.driver, cfg.vehicle, cfg.chassis, sc.path, sc.speed_ref_mps, sc.open_loop_steer_rad);
  VehicleState s;
  s.vx = sc.initial_speed_mps;
  for (auto& w : s.omega) w = s.vx / cfg.vehicle.wheel_radius_m;
  double t = 0;
  const double dt = 1e-3;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i, t += dt) model.Step(s, driver.Update(s, t, dt), dt);
    benchmark::DoNotOptimize(s.vx);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The whole of `mubench simulate`: simulation and the dataset written to a
// temporary folder (the CSV's formatting included).
void RunAndWrite(benchmark::State& state, double rate_hz) {
  SimulationConfig cfg;
  cfg.scenario = "chicane";
  cfg.rate_hz = rate_hz;
  const auto dir = std::filesystem::temp_directory_path() / "mubench-bench-simulator";
  std::filesystem::create_directories(dir);
  const std::string stem = (dir / "chicane").string();
  double simulated = 0;
  for (auto _ : state) {
    const Dataset ds = Simulate(cfg);
    WriteDataset(ds, stem);
    simulated += static_cast<double>(ds.rows()) / rate_hz;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
void BM_SimulateAndWriteChicaneDefault(benchmark::State& state) { RunAndWrite(state, 426.0); }
void BM_SimulateAndWriteChicane1kHz(benchmark::State& state) { RunAndWrite(state, 1000.0); }

// One tire evaluation (ForcesTan, the simulator's call) per family, over a
// sweep of combined slips from the linear range to sliding at a realistic
// load; the counter is evaluations per second.
void TireEval(benchmark::State& state, const char* family) {
  TireParams p;
  p.cornering_stiffness_n_per_rad = 60000.0;
  p.nominal_load_n = 4244.0;
  if (std::string(family) == "dugoff" || std::string(family) == "brush") p.load_sensitivity_p = 0.0;
  const auto tire = CreateTireModel(family, p);
  constexpr int kPoints = 256;
  double tan_alpha[kPoints], kappa[kPoints], fz[kPoints];
  for (int i = 0; i < kPoints; ++i) {
    tan_alpha[i] = 0.15 * std::sin(0.05 * i);
    kappa[i] = 0.03 * std::cos(0.07 * i);
    fz[i] = 4244.0 + 1500.0 * std::sin(0.11 * i);
  }
  double sum = 0;
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) {
      const TireForces f = tire->ForcesTan(fz[i], kappa[i], tan_alpha[i], 0.9);
      sum += f.fx_n + f.fy_n;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kPoints, benchmark::Counter::kIsRate);
  state.counters["ns_per_eval"] = benchmark::Counter(static_cast<double>(state.iterations()) * kPoints,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_TireEval_MagicFormula(benchmark::State& state) { TireEval(state, "magic_formula"); }
void BM_TireEval_Tmeasy(benchmark::State& state) { TireEval(state, "tmeasy"); }
void BM_TireEval_Dugoff(benchmark::State& state) { TireEval(state, "dugoff"); }
void BM_TireEval_Brush(benchmark::State& state) { TireEval(state, "brush"); }

BENCHMARK(BM_PhysicsOnly1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateAndWriteChicaneDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateAndWriteChicane1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TireEval_MagicFormula)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TireEval_Tmeasy)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TireEval_Dugoff)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TireEval_Brush)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimulateChicaneDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateChicane1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateCircle1kHz)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mubench

MUBENCH_BENCHMARK_MAIN();
