// Observer step times: EKF and UKF (forces mode) and their mu variants, on the
// seed's chicane (dry, default noise). One iteration is one sensor sample.
#include <benchmark/benchmark.h>

#include "benchmarks/bench_main.h"
#include "core/force_source.h"
#include "core/sensor_sample.h"
#include "datasets/simulator.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/filter_mu.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

const Dataset& Data() {
  static const Dataset ds = Simulate(SimulationConfig{});
  return ds;
}

void BM_ObserverStep(benchmark::State& state, const char* name) {
  auto obs = CreateObserver(name);
  obs->Reset(Data().meta.vehicle);
  const auto samples = SensorSamples(Data());
  std::size_t i = 0;
  double t = 0;
  for (auto _ : state) {
    SensorSample s = samples[i];
    s.t = (t += 1 / 426.0);
    benchmark::DoNotOptimize(obs->Update(s).tires[0].fy_n);
    if (++i == samples.size()) i = 0;
  }
}
BENCHMARK_CAPTURE(BM_ObserverStep, truth, "truth");
BENCHMARK_CAPTURE(BM_ObserverStep, measured, "measured");
BENCHMARK_CAPTURE(BM_ObserverStep, linear_kf, "linear_kf");
BENCHMARK_CAPTURE(BM_ObserverStep, ekf, "ekf");
BENCHMARK_CAPTURE(BM_ObserverStep, ukf, "ukf");

void BM_JointStep(benchmark::State& state, const char* name) {
  auto est = CreateVehicleEstimator(name);
  est->Reset(Data().meta.vehicle);
  const auto samples = SensorSamples(Data());
  std::size_t i = 0;
  double t = 0;
  for (auto _ : state) {
    SensorSample s = samples[i];
    s.t = (t += 1 / 426.0);
    benchmark::DoNotOptimize(est->Update(s)[0].status);
    if (++i == samples.size()) i = 0;
  }
}
// What the harness times as a job's observer share: RunObserver over the
// whole dataset (sensor samples built, every step, the outputs kept), per sample.
void BM_RunObserver(benchmark::State& state, const char* name) {
  auto obs = CreateObserver(name);
  for (auto _ : state) benchmark::DoNotOptimize(RunObserver(*obs, Data()).size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * Data().rows()));
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * Data().rows()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_RunObserver, truth, "truth")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RunObserver, linear_kf, "linear_kf")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RunObserver, ukf, "ukf")->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_JointStep, ekf_mu, "ekf_mu");
BENCHMARK_CAPTURE(BM_JointStep, ukf_mu, "ukf_mu");

}  // namespace
}  // namespace mubench

MUBENCH_BENCHMARK_MAIN();
