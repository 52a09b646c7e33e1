// Simulator speed: simulated seconds per wall-clock second, at the default
// configuration (426 Hz output, 1278 Hz internal) and at exactly 1 kHz internal.
#include <benchmark/benchmark.h>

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

BENCHMARK(BM_SimulateChicaneDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateChicane1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateCircle1kHz)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mubench

BENCHMARK_MAIN();
