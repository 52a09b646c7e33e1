// Simulator speed: simulated seconds per wall-clock second, at the default
// configuration (426 Hz output, 1278 Hz internal) and at exactly 1 kHz internal.
#include <benchmark/benchmark.h>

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

BENCHMARK(BM_PhysicsOnly1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateChicaneDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateChicane1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateCircle1kHz)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mubench

BENCHMARK_MAIN();
