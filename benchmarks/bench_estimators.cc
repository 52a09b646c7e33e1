// Estimator latency: window solvers per 2000-sample window (the fit alone,
// cold and warm, and the whole sliding-window update that builds the window,
// fits, bounds and runs the excitation test), the excitation test alone,
// online estimators per sample. Data: the seed's chicane on a wet road,
// Magic-Formula truth with sensor noise, front-left hub forces.
//
// Goals on a 2-core x86-64 (portable build), measured numbers in
// docs/performance.md: lm fit <= 10 us per 2000-sample window cold and
// <= 3 us warm (step 50); the whole window update <= 2 x the fit; exact cold
// <= 2 x lm; online updates <= 30 ns per sample, the excitation assessment
// (every online_assess_every samples) reported apart.
#include <benchmark/benchmark.h>

#include "benchmarks/bench_main.h"
#include <algorithm>
#include <chrono>

#include "core/force_source.h"
#include "core/rng.h"
#include "datasets/simulator.h"
#include "estimators/brush_lm.h"
#include "estimators/ceres_lm.h"
#include "estimators/claim_memory.h"
#include "estimators/exact.h"
#include "estimators/exact_incremental.h"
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

// The windows of a run with window 2000, step 50, in order.
const std::vector<DugoffWindow>& Windows50() {
  static const std::vector<DugoffWindow> ws = [] {
    std::vector<DugoffWindow> out;
    const auto& s = Samples();
    for (std::size_t start = 0; start + 2000 <= s.size(); start += 50) {
      DugoffWindow w;
      for (std::size_t i = start; i < start + 2000; ++i)
        if (IsUsable(s[i], 1e-3)) w.Add(s[i]);
      out.push_back(std::move(w));
    }
    return out;
  }();
  return ws;
}

// lm with warm_start over consecutive windows (step 50): each fit starts from
// the one before. At the end of the run the solver restarts (untimed, cold).
void BM_FitWarm(benchmark::State& state) {
  LmOptions o;
  o.warm_start = true;
  LmSolver solver(o);
  const auto& ws = Windows50();
  solver.Fit(ws[0]);
  std::size_t k = 1;
  long long fits = 0, iterations = 0;
  int max_iterations = 0;
  for (auto _ : state) {
    if (k == ws.size()) {
      state.PauseTiming();
      solver.Reset();
      solver.Fit(ws[0]);
      k = 1;
      state.ResumeTiming();
    }
    const WindowFit f = solver.Fit(ws[k++]);
    benchmark::DoNotOptimize(f.mu);
    ++fits;
    iterations += f.iterations;
    max_iterations = std::max(max_iterations, f.iterations);
  }
  state.counters["samples"] = static_cast<double>(Window().size());
  state.counters["solver_iterations"] = fits ? static_cast<double>(iterations) / static_cast<double>(fits) : 0.0;
  state.counters["max_iterations"] = max_iterations;
}
BENCHMARK(BM_FitWarm)->Name("BM_Fit/lm_warm_step50")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, exact, std::make_shared<ExactSolver>(ExactOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, ceres_lm, std::make_shared<CeresLmSolver>(CeresLmOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, nlopt_LD_MMA, std::make_shared<NloptSolver>(Nlopt("LD_MMA")))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, nlopt_LN_BOBYQA, std::make_shared<NloptSolver>(Nlopt("LN_BOBYQA")))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, lm_joint, std::make_shared<LmJointSolver>(LmJointOptions{}))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Fit, brush_lm, std::make_shared<BrushLmSolver>(BrushLmOptions{}))->Unit(benchmark::kMicrosecond);
BrushLmOptions BrushJoint() {
  BrushLmOptions o;
  o.fit_stiffness = true;
  return o;
}
BENCHMARK_CAPTURE(BM_Fit, brush_lm_fit_stiffness, std::make_shared<BrushLmSolver>(BrushJoint()))->Unit(benchmark::kMicrosecond);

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
BENCHMARK_CAPTURE(BM_WindowEstimator, brush_lm, "brush_lm")->Unit(benchmark::kMicrosecond);

// A window estimator's cost per sample over a long stream (fits and, with
// change detection, its per-sample test and any refits): items = samples.
void BM_WindowStream(benchmark::State& state, const char* name, OptionMap options) {
  auto est = CreateEstimator(name, options);
  const auto& s = Samples();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est->Update(s[i]).status);
    if (++i == s.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_WindowStream, lm, "lm", {})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_WindowStream, lm_no_detection, "lm", {{"change_detection", "false"}})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_WindowStream, brush_lm, "brush_lm", {})->Unit(benchmark::kNanosecond);
// trail on the hub's moments, and on the steering column (its front-axle model, the friction fitted).
BENCHMARK_CAPTURE(BM_WindowStream, trail, "trail", {})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_WindowStream, trail_column, "trail", {{"moment", "steer_torque"}})->Unit(benchmark::kNanosecond);
// The Magic Formula shape with load sensitivity (trail-mf of the families suite).
BENCHMARK_CAPTURE(BM_WindowStream, trail_mf, "trail", {{"shape", "magic_formula"}, {"load_sensitivity_p", "2"}})->Unit(benchmark::kNanosecond);

// The claim memory alone (estimators/claim_memory.h), which every built-in
// estimator runs its answer through: one Apply per sample over the stream,
// the claim a bound it supports half the time; items = samples.
void BM_ClaimMemory(benchmark::State& state) {
  ClaimMemory memory;
  const auto& s = Samples();
  MuEstimate claim;
  claim.status = MuStatus::kLowerBound;
  claim.mu_lower = 0.3;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(memory.Apply(s[i], claim).status);
    if (++i == s.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClaimMemory)->Unit(benchmark::kNanosecond);

// slip_slope over mild traction ramps on the four roads (measured Fx, kappa):
// items = samples.
const std::vector<TireSample>& RampSamples() {
  static const std::vector<TireSample> s = [] {
    SimulationConfig cfg;
    cfg.scenario = "traction_ramp";
    cfg.roads = {{"dry", 0.9}, {"wet", 0.6}, {"snow", 0.2}, {"ice", 0.05}};
    cfg.mode = RoadMode::kConcat;
    return TireSamplesFromColumns(Simulate(cfg), "", kFL);
  }();
  return s;
}
void BM_SlipSlopeStream(benchmark::State& state, OptionMap options) {
  auto est = CreateEstimator("slip_slope", options);
  const auto& s = RampSamples();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(est->Update(s[i]).status);
    if (++i == s.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_SlipSlopeStream, slip_slope, {})->Name("BM_WindowStream/slip_slope")->Unit(benchmark::kNanosecond);
// With a slope-to-mu map (the linear slope, its halves' check): slip_slope-map of the families suite.
BENCHMARK_CAPTURE(BM_SlipSlopeStream, slip_slope_map, {{"slope_map", "3.58:0.05,5.06:0.1,7.16:0.2,10.12:0.4,12.39:0.6,15.18:0.9,17.53:1.2"}})
    ->Name("BM_WindowStream/slip_slope_map")
    ->Unit(benchmark::kNanosecond);

// The whole window update: the one Update that completes a window (builds it
// from the ring, fits, bounds, runs the excitation test), timed alone while
// the estimator runs through the data; `fit_us` is the solver's share.
void BM_WindowUpdate(benchmark::State& state, const char* name, OptionMap options) {
  auto est = CreateEstimator(name, options);
  const auto& s = Samples();
  std::size_t i = 0;
  double fit_ns = 0, updates = 0;
  for (auto _ : state) {
    for (;;) {
      if (i == s.size()) {
        est->Reset();
        i = 0;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const MuEstimate e = est->Update(s[i++]);
      const auto t1 = std::chrono::steady_clock::now();
      if (e.solved && e.fit_ns > 0) {
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        fit_ns += e.fit_ns;
        ++updates;
        break;
      }
    }
  }
  state.counters["fit_us"] = updates ? fit_ns / updates / 1e3 : 0.0;
}
BENCHMARK_CAPTURE(BM_WindowUpdate, lm, "lm", {})->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, lm_warm_step50, "lm", {{"step", "50"}, {"warm_start", "true"}})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, exact, "exact", {})->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, brush_lm, "brush_lm", {})->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, trail, "trail", {})->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, trail_mf, "trail", {{"shape", "magic_formula"}, {"load_sensitivity_p", "2"}})->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_WindowUpdate, lm_no_detection, "lm", {{"change_detection", "false"}})->UseManualTime()->Unit(benchmark::kMicrosecond);

// The excitation test alone on one window (the bound given), and the bound.
void BM_ExcitationTest(benchmark::State& state) {
  const DugoffWindow& w = Window();
  const ExcitationOptions o;
  ExcitationWorkspace ws;
  const double bound = LowerBoundOf(w.terms().data(), w.size(), o.bound_quantile, 40.0, ws);
  for (auto _ : state) {
    const ExcitationVerdict v = AssessTerms(w.terms().data(), w.size(), 1.0, bound, o, ws);
    benchmark::DoNotOptimize(v.determined);
  }
}
BENCHMARK(BM_ExcitationTest)->Unit(benchmark::kMicrosecond);

void BM_LowerBound(benchmark::State& state) {
  const DugoffWindow& w = Window();
  const ExcitationOptions o;
  ExcitationWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(LowerBoundOf(w.terms().data(), w.size(), o.bound_quantile, 40.0, ws));
}
BENCHMARK(BM_LowerBound)->Unit(benchmark::kMicrosecond);

// The compatibility entry (allocates its buffers, computes the bound itself).
void BM_AssessWindow(benchmark::State& state) {
  const ExcitationOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(AssessWindow(Window(), 1.0, 1e6, o).determined);
}
BENCHMARK(BM_AssessWindow)->Unit(benchmark::kMicrosecond);

// exact_incremental: the amortised cost of one update at window 2000 (drop
// the oldest sample, add the new one, search, and the excitation test every
// 426 updates), cycling through the wet chicane (measured) or a circle ramp
// to the limit (truth forces). Counters: the slowest single update (its own
// steady_clock timing, so it includes the clock's ~20 ns) with the median and
// the 99.9th percentile, pieces solved and
// subtrees bounded per search. Compare with BM_Fit/exact (one cold window).
const std::vector<TireSample>& CircleTruth() {
  static const std::vector<TireSample> s = [] {
    SimulationConfig cfg;
    cfg.scenario = "circle";
    cfg.roads = {{"wet", 0.6}};
    cfg.scenario_params["duration_s"] = 30.0;
    return TireSamplesFromColumns(Simulate(cfg), "true_", kFL);
  }();
  return s;
}

void BM_ExactIncrementalPerSample(benchmark::State& state, const std::vector<TireSample>& (*data)(), int assess_every) {
  ExactIncrementalOptions o;
  o.assess_every = assess_every;
  ExactIncrementalEstimator est(o);
  const auto& s = data();
  std::size_t i = 0;
  for (; i < 2000; ++i) est.Update(s[i]);  // a full window before timing
  std::vector<double> times;
  times.reserve(1 << 20);
  double pieces = 0, nodes = 0, updates = 0;
  int max_pieces = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const MuEstimate e = est.Update(s[i]);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(e.status);
    times.push_back(ns);
    pieces += est.last_minimum().pieces;
    nodes += est.last_minimum().nodes;
    max_pieces = std::max(max_pieces, est.last_minimum().pieces);
    ++updates;
    if (++i == s.size()) i = 0;
  }
  // Percentiles of the single updates: on a shared machine the maximum is
  // often a preemption, so the 99.9th percentile is reported with it.
  std::sort(times.begin(), times.end());
  auto at = [&](double q) { return times.empty() ? 0.0 : times[static_cast<std::size_t>(q * static_cast<double>(times.size() - 1))]; };
  state.counters["p50_update_ns"] = at(0.5);
  state.counters["p999_update_ns"] = at(0.999);
  state.counters["worst_update_ns"] = at(1.0);
  state.counters["pieces_per_search"] = pieces / std::max(1.0, updates);
  state.counters["max_pieces"] = max_pieces;
  state.counters["subtrees_per_search"] = nodes / std::max(1.0, updates);
}
BENCHMARK_CAPTURE(BM_ExactIncrementalPerSample, wet_chicane_measured, Samples, 426);
BENCHMARK_CAPTURE(BM_ExactIncrementalPerSample, circle_truth, CircleTruth, 426);
BENCHMARK_CAPTURE(BM_ExactIncrementalPerSample, wet_chicane_measured_no_assessment, Samples, 1000000000);

// The search alone on one fixed window (no bookkeeping, no excitation test):
// the wet chicane's first window, and two built to defeat the bound: every
// force at the linear tire's plus 0.1 % noise (the cost is nearly flat near
// and above the breakpoints), and forces that are pure noise (uniform in
// [0, lin]: no minimum stands out, many pieces have similar costs).
void BM_ExactIncrementalSearch(benchmark::State& state, int mode) {
  IncrementalDugoffCost cost(2000);
  Rng rng(5);
  std::uint32_t id = 0;
  for (const auto& t : Window().terms()) {
    DugoffTerm x = t;
    if (mode == 1) x.y = x.lin + 1e-3 * x.lin * rng.Gaussian();
    if (mode == 2) x.y = x.lin * rng.Uniform();
    cost.Insert(id++, x);
  }
  IncrementalDugoffCost::Minimum m;
  for (auto _ : state) {
    m = cost.Minimise(0.01, 2.0);
    benchmark::DoNotOptimize(m.mu);
  }
  state.counters["pieces"] = m.pieces;
  state.counters["subtrees"] = m.nodes;
  state.counters["samples"] = static_cast<double>(cost.size());
}
BENCHMARK_CAPTURE(BM_ExactIncrementalSearch, wet_chicane_window, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ExactIncrementalSearch, adversarial_linear_forces, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ExactIncrementalSearch, adversarial_noise_forces, 2)->Unit(benchmark::kMicrosecond);

// One estimator's updates, cycling through the wet chicane.
void RunUpdates(benchmark::State& state, MuEstimator& est) {
  const auto& s = Samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const MuEstimate e = est.Update(s[i]);
    benchmark::DoNotOptimize(e.status);
    if (++i == s.size()) i = 0;
  }
}

// Online estimators: time per sample, with and without the excitation test.
void BM_OnlinePerSample(benchmark::State& state, const char* name, bool excitation) {
  RunUpdates(state, *CreateEstimator(name, {{"excitation", excitation ? "true" : "false"}}));
}
BENCHMARK_CAPTURE(BM_OnlinePerSample, gradient_descent, "gradient_descent", true);
BENCHMARK_CAPTURE(BM_OnlinePerSample, rls, "rls", true);
BENCHMARK_CAPTURE(BM_OnlinePerSample, gradient_descent_no_excitation_test, "gradient_descent", false);
BENCHMARK_CAPTURE(BM_OnlinePerSample, rls_no_excitation_test, "rls", false);

// The per-sample update alone: the assessment (every online_assess_every
// samples) pushed out of the run, so only the update law and the bookkeeping
// of the excitation memory remain.
void BM_OnlineStep(benchmark::State& state, const char* name) {
  RunUpdates(state, *CreateEstimator(name, {{"online_assess_every", "1000000000"}}));
}
BENCHMARK_CAPTURE(BM_OnlineStep, gradient_descent, "gradient_descent");
BENCHMARK_CAPTURE(BM_OnlineStep, rls, "rls");

// imm: one step per sample and wheel (the mode bank's mixing, four EKFs and
// the probabilities), cycling through the wet chicane (measured forces);
// with the bound over its 2000-sample memory every 426 samples (amortised),
// and with the bound pushed out of the run (the step alone).
void BM_ImmPerSample(benchmark::State& state, const char* assess_every) {
  RunUpdates(state, *CreateEstimator("imm", {{"assess_every", assess_every}}));
}
BENCHMARK_CAPTURE(BM_ImmPerSample, wet_chicane_measured, "426");
BENCHMARK_CAPTURE(BM_ImmPerSample, wet_chicane_measured_step_only, "1000000000");

// One assessment of the online excitation test over a full memory (2000
// samples); amortised over online_assess_every = 426 samples it is
// `per_sample_ns` per sample.
void BM_OnlineAssess(benchmark::State& state) {
  const ExcitationOptions o;
  OnlineExcitation ex(o);
  const auto& s = Samples();
  for (std::size_t i = 0, n = 0; n < static_cast<std::size_t>(o.online_memory); ++i)
    if (IsUsable(s[i], 1e-3)) {
      ex.Add(DugoffWindow::TermOf(s[i]));
      ++n;
    }
  for (auto _ : state) {
    ex.Assess(0.6);
    benchmark::DoNotOptimize(ex.verdict().determined);
  }
  state.counters["per_sample_ns"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * o.online_assess_every, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OnlineAssess)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mubench

MUBENCH_BENCHMARK_MAIN();
