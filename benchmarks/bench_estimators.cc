// Estimator latency: window solvers per 2000-sample window (the fit alone, and
// the whole sliding-window update that builds the window and runs the
// excitation test), online estimators per sample. Data: the seed's chicane on
// a wet road, Magic-Formula truth with sensor noise, front-left hub forces.
#include <benchmark/benchmark.h>

#include "core/force_source.h"
#include "datasets/simulator.h"
#include "estimators/ceres_lm.h"
#include "estimators/exact.h"
#include "estimators/lm.h"
#include "estimators/lm_joint.h"
#include "estimators/nlopt_fit.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

const std::vector<TireSample>& Samples() {
  static const std::vector<TireSample> s = [] {
    SimulationConfig cfg;
    cfg.roads = {{"wet", 0.6}};
    return TireSamplesFromColumns(Simulate(cfg), "", kFL);
  }();
  return s;
}

const DugoffWindow& Window() {
  static const DugoffWindow w = [] {
    DugoffWindow win;
    const auto& s = Samples();
    for (std::size_t i = 0; i < 2000; ++i)
      if (IsUsable(s[i], 1e-3)) win.Add(s[i]);
    return win;
  }();
  return w;
}

void BM_Fit(benchmark::State& state, std::shared_ptr<WindowSolver> solver) {
  int iterations = 0;
  for (auto _ : state) {
    const WindowFit f = solver->Fit(Window());
    iterations = f.iterations;
    benchmark::DoNotOptimize(f.mu);
  }
  state.counters["samples"] = static_cast<double>(Window().size());
  state.counters["solver_iterations"] = iterations;
}

NloptOptions Nlopt(const char* algorithm) {
  NloptOptions o;
  o.algorithm = algorithm;
  return o;
}

BENCHMARK_CAPTURE(BM_Fit, lm, std::make_shared<LmSolver>(LmOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, exact, std::make_shared<ExactSolver>(ExactOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, ceres_lm, std::make_shared<CeresLmSolver>(CeresLmOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, nlopt_LD_MMA, std::make_shared<NloptSolver>(Nlopt("LD_MMA")))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, nlopt_LN_BOBYQA, std::make_shared<NloptSolver>(Nlopt("LN_BOBYQA")))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, lm_joint, std::make_shared<LmJointSolver>(LmJointOptions{}))->Unit(benchmark::kMicrosecond);

// A whole window through the estimator interface: 2000 updates, one fit.
void BM_WindowEstimator(benchmark::State& state, const char* name) {
  auto est = CreateEstimator(name);
  const auto& s = Samples();
  for (auto _ : state) {
    est->Reset();
    MuEstimate e;
    for (std::size_t i = 0; i < 2000; ++i) e = est->Update(s[i]);
    benchmark::DoNotOptimize(e.status);
  }
}
BENCHMARK_CAPTURE(BM_WindowEstimator, lm, "lm")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowEstimator, exact, "exact")->Unit(benchmark::kMicrosecond);

// Online estimators: time per sample, with and without the excitation test.
void BM_OnlinePerSample(benchmark::State& state, const char* name, bool excitation) {
  auto est = CreateEstimator(name, {{"excitation", excitation ? "true" : "false"}});
  const auto& s = Samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const MuEstimate e = est->Update(s[i]);
    benchmark::DoNotOptimize(e.status);
    if (++i == s.size()) i = 0;
  }
}
BENCHMARK_CAPTURE(BM_OnlinePerSample, gradient_descent, "gradient_descent", true);
BENCHMARK_CAPTURE(BM_OnlinePerSample, rls, "rls", true);
BENCHMARK_CAPTURE(BM_OnlinePerSample, gradient_descent_no_excitation_test, "gradient_descent", false);
BENCHMARK_CAPTURE(BM_OnlinePerSample, rls_no_excitation_test, "rls", false);

}  // namespace
}  // namespace mubench

BENCHMARK_MAIN();
