#include "benchmarks/harness/runner.h"

#include "datasets/import_map.h"
#include "datasets/log_import.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <memory>

#include <fmt/format.h>

#include "benchmarks/harness/job_pool.h"
#include "benchmarks/harness/progress.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/force_source.h"
#include "core/grip_margin.h"
#include "core/sensor_sample.h"
#include "core/stopwatch.h"
#include "datasets/simulator.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/filter_mu.h"
#include "estimators/registry.h"

namespace mubench {

namespace {

SimulationConfig SuiteSimulationConfig(const SuiteDataset& d) {
  SimulationConfig cfg;
  if (!d.vehicle.empty()) SelectVehicle(cfg, d.vehicle, "suite dataset " + d.label);
  if (!d.tire.empty()) SelectTire(cfg, d.tire, "suite dataset " + d.label);
  // An instance's own tire shape (suite.h, InstanceOf): no longer the preset
  // as named, so the dataset names the family and lists the values.
  for (const auto& [k, v] : d.tire_params) cfg.tire.Set(k, v, "suite dataset " + d.label);
  if (!d.tire_params.empty()) cfg.tire_preset.clear();
  cfg.scenario = d.scenario;
  cfg.scenario_params = d.params;
  cfg.roads.clear();
  for (const auto& r : d.roads) cfg.roads.push_back(ParseRoadState(r, "suite dataset " + d.label));
  // An instance's own friction per road (suite.h, InstanceOf).
  for (std::size_t i = 0; i < d.road_mu.size() && i < cfg.roads.size(); ++i)
    if (std::isfinite(d.road_mu[i])) cfg.roads[i].mu = d.road_mu[i];
  cfg.mode = d.mode == "continuous" ? RoadMode::kContinuous : d.mode == "concat" && d.roads.size() > 1 ? RoadMode::kConcat : RoadMode::kSingle;
  cfg.road_params = d.road_params;
  cfg.road_start_m = d.road_start_m;
  cfg.mu_right = d.mu_right;
  cfg.distance_m = d.distance_m;
  cfg.seed = d.seed;
  cfg.noise = d.noise;
  if (d.noise && d.noise_profile != "default") {
    cfg.sensors = SensorOptions::Profile(d.noise_profile, "suite dataset " + d.label);
    cfg.noise_profile = d.noise_profile;
  }
  if (d.noise && d.drift_scale != 1.0) {
    for (const auto& name : SensorOptions::Names()) cfg.sensors.Find(name)->drift *= d.drift_scale;
    cfg.noise_profile += fmt::format(" (drift x{})", d.drift_scale);
  }
  for (const auto& [k, v] : d.vehicle_mismatch) cfg.vehicle_mismatch.Set(k, v, "suite dataset " + d.label);
  cfg.name = d.label;
  return cfg;
}

}  // namespace

void CheckSuiteDataset(const SuiteDataset& d) {
  const std::string where = "suite dataset " + d.label;
  if (!d.file.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!d.import_map.empty()) {
      if (!fs::exists(d.file, ec)) throw InputError(fmt::format("{}: key 'file': {}: no such file or folder", where, d.file));
      std::string map_path;
      (void)ParseImportMap(LoadImportMapText(d.import_map, &map_path), map_path);
      return;
    }
    for (const char* ext : {".csv", ".json"})
      if (!fs::is_regular_file(d.file + ext, ec))
        throw InputError(fmt::format("{}: key 'file': {}{}: no such file (a dataset is DIR/NAME.csv and DIR/NAME.json)", where, d.file, ext));
    return;
  }
  // Everything a simulation checks before it runs: names, parameters, the
  // written vehicle (vehicle_mismatch) and the number of samples.
  CheckSimulation(SuiteSimulationConfig(d));
}

Dataset BuildSuiteDataset(const SuiteDataset& d) {
  if (!d.file.empty() && !d.import_map.empty()) {
    // A log through its import map (docs/import.md), named by its label.
    std::string map_path;
    const std::string text = LoadImportMapText(d.import_map, &map_path);
    ImportOptions o;
    o.name = d.label;
    o.generator = "suite dataset " + d.label;
    return ImportLog(ParseImportMap(text, map_path), d.file, o);
  }
  if (!d.file.empty()) return ReadDataset(d.file);
  return Simulate(SuiteSimulationConfig(d));
}

namespace {

// Instantaneous true combined utilisation (empty where the dataset has no true forces).
std::vector<double> InstantUtilisation(const Dataset& ds, int w) {
  const std::string sw(kWheelNames[w]);
  const auto* fx = ds.Find("true_fx_" + sw);
  const auto* fy = ds.Find("true_fy_" + sw);
  const auto* fz = ds.Find("true_fz_" + sw);
  const auto mu = TrueMu(ds, w);
  if (!fy || !fz) return {};
  std::vector<double> inst(ds.rows(), kNaN);
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    const double f = fx ? std::hypot((*fx)[i], (*fy)[i]) : std::abs((*fy)[i]);
    inst[i] = f / (mu[i] * (*fz)[i]);
  }
  return inst;
}

}  // namespace

std::vector<double> TrueNearLimitShare(const Dataset& ds, int w, double level) {
  const auto inst = InstantUtilisation(ds, w);
  std::vector<double> share(ds.rows(), kNaN);
  if (inst.empty()) return share;
  std::size_t above = 0;
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    above += inst[i] > level;
    if (i >= 2000) above -= inst[i - 2000] > level;
    share[i] = static_cast<double>(above) / static_cast<double>(std::min<std::size_t>(i + 1, 2000));
  }
  return share;
}

std::vector<double> TrueUtilisation(const Dataset& ds, int w) {
  const auto inst = InstantUtilisation(ds, w);
  std::vector<double> u(ds.rows(), kNaN);
  if (inst.empty()) return u;
  // Sliding maximum with a monotonic deque of indices.
  std::vector<std::size_t> q(ds.rows());
  std::size_t head = 0, tail = 0;
  for (std::size_t i = 0; i < ds.rows(); ++i) {
    while (tail > head && inst[q[tail - 1]] <= inst[i]) --tail;
    q[tail++] = i;
    if (q[head] + 2000 <= i) ++head;
    u[i] = inst[q[head]];
  }
  return u;
}

namespace {

struct Prepared {
  Dataset ds;
  std::map<std::string, std::vector<TireStates>> forces;
  std::map<std::string, double> observer_ns, observer_cpu_ns;  ///< per force source, over the whole dataset
  std::vector<SensorSample> sensors;
};

// A dataset with its observers' outputs, built by the first job that needs it
// (the others wait for it) and freed when its last job is done.
struct DatasetSlot {
  std::mutex mu;
  std::shared_ptr<const Prepared> data;
  std::size_t remaining = 0;  ///< jobs of this shard still to finish with it
};

std::shared_ptr<const Prepared> Acquire(DatasetSlot& slot, const SuiteDataset& d, const std::vector<std::string>& forces) {
  std::lock_guard<std::mutex> lock(slot.mu);
  if (!slot.data) {
    auto p = std::make_shared<Prepared>();
    p->ds = BuildSuiteDataset(d);
    // The samples are built once (data loading, not observing) and every
    // observer runs over them; its share times its Update calls alone.
    p->sensors = SensorSamples(p->ds);
    for (const auto& f : forces) {
      auto obs = CreateObserver(f);
      ObserverTime time;
      p->forces[f] = RunObserver(*obs, p->ds.meta.vehicle, p->sensors, &time);
      p->observer_ns[f] = time.wall_ns;
      p->observer_cpu_ns[f] = time.cpu_ns;
    }
    slot.data = std::move(p);
  }
  return slot.data;
}

void Release(DatasetSlot& slot) {
  std::lock_guard<std::mutex> lock(slot.mu);
  if (--slot.remaining == 0) slot.data.reset();
}

// Updates are timed in blocks (two reads of each clock per block, not per
// update; the thread CPU clock costs about 1.5 us a read on a KVM guest), their
// estimates kept in a buffer of at most 256 kB that stays in cache.
template <class Out>
constexpr std::size_t BlockOf() {
  return std::clamp<std::size_t>((256u << 10) / sizeof(Out), 64, 1024);
}

// The solve times of one update: its estimate's, with the twins' where the
// updates are repeated (RunOptions::repeat_updates; `twins` of them, in
// `twin_out` at `stride`). The twins repeat the same computation on the same
// inputs, so the CPU time of the group is that of its CPU-sampled members
// scaled up to all of them.
template <class Out, class Pick>
void AddSolve(const MuEstimate& e, const Out* twin_out, std::size_t twins, Pick pick, TimingRun& run) {
  if (!e.solved) return;
  double wall = e.solve_ns, fit = e.fit_ns, cpu = std::isfinite(e.solve_cpu_ns) ? e.solve_cpu_ns : 0.0;
  std::size_t sampled = std::isfinite(e.solve_cpu_ns);
  for (std::size_t t = 0; t < twins; ++t) {
    const MuEstimate& x = pick(twin_out[t]);
    if (!x.solved) continue;
    wall += x.solve_ns;
    fit += x.fit_ns;
    if (std::isfinite(x.solve_cpu_ns)) cpu += x.solve_cpu_ns, ++sampled;
  }
  run.solve_ns.push_back(wall);
  if (fit > 0) run.fit_ns.push_back(fit);
  if (sampled > 0) run.solve_cpu_ns.push_back(cpu * static_cast<double>(twins + 1) / static_cast<double>(sampled));
}

// Runs one estimator over a job's inputs `repetitions` times; `record` sees
// every estimate of the first run, in order. With `repeat` > 1 (a test of the
// gate), every update is done that many times, by twins fed the same inputs,
// inside the timed block.
template <class Estimator, class Input, class Pick>
void TimeRuns(const std::function<std::unique_ptr<Estimator>()>& make, const std::vector<Input>& inputs, Pick pick, int repetitions,
              int repeat, JobTiming& timing, const std::function<void(std::size_t, const MuEstimate&)>& record) {
  using Out = decltype(std::declval<Estimator&>().Update(inputs.front()));
  constexpr std::size_t kBlock = BlockOf<Out>();
  const std::size_t n_twins = static_cast<std::size_t>(repeat - 1);
  std::vector<Out> buffer(kBlock), twin_buffer(kBlock * n_twins);  // twin t of update k at k * n_twins + t
  for (int rep = 0; rep < repetitions; ++rep) {
    auto est = make();
    std::vector<std::unique_ptr<Estimator>> twins;
    for (int k = 1; k < repeat; ++k) twins.push_back(make());
    TimingRun run;
    for (std::size_t i0 = 0; i0 < inputs.size(); i0 += kBlock) {
      const std::size_t m = std::min(kBlock, inputs.size() - i0);
      const Stopwatch sw;
      if (twins.empty()) {
        for (std::size_t k = 0; k < m; ++k) buffer[k] = est->Update(inputs[i0 + k]);
      } else {
        for (std::size_t k = 0; k < m; ++k) {
          for (std::size_t t = 0; t < n_twins; ++t) twin_buffer[k * n_twins + t] = twins[t]->Update(inputs[i0 + k]);
          buffer[k] = est->Update(inputs[i0 + k]);
        }
      }
      run.compute_ns += sw.WallNs();
      run.compute_cpu_ns += sw.CpuNs();
      for (std::size_t k = 0; k < m; ++k) {
        const MuEstimate& e = pick(buffer[k]);
        AddSolve(e, twin_buffer.data() + k * n_twins, n_twins, pick, run);
        if (rep == 0) record(i0 + k, e);
      }
    }
    // The machine as this repetition saw it (the gate's divisor).
    const ReferencePass ref = TimeReferencePass();
    run.reference_ns = ref.wall_ns;
    run.reference_cpu_ns = ref.cpu_ns;
    timing.runs.push_back(std::move(run));
  }
}

}  // namespace

std::vector<double> CarBound(const Dataset& ds) {
  std::vector<double> out(ds.rows(), NAN);
  const auto* ax = ds.Find("ax");
  const auto* ay = ds.Find("ay");
  if (!ax || !ay) return out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = std::sqrt((*ax)[i] * (*ax)[i] + (*ay)[i] * (*ay)[i]) / kGravity - kCarBoundMargin;
  return out;
}

std::size_t RunSuite(const Suite& suite, const RunOptions& ro, const std::function<void(std::size_t, JobResult&&)>& sink) {
  if (ro.jobs < 1) throw InputError("--jobs: expected at least 1");
  if (ro.repetitions < 1) throw InputError("--repetitions: expected at least 1");
  if (ro.repeat_updates < 1 || ro.repeat_updates > 4) throw InputError("--test-repeat-updates: expected 1 to 4");
  if (ro.shard_count < 1 || ro.shard_index < 0 || ro.shard_index >= ro.shard_count)
    throw InputError(fmt::format("--shard: expected I/N with 0 <= I < N, found {}/{}", ro.shard_index, ro.shard_count));
  // Every dataset's keys are checked before any job runs (a missing file or a
  // vehicle_mismatch the simulator refuses once stopped a run halfway).
  for (const auto& d : suite.datasets) CheckSuiteDataset(d);
  struct Job {
    std::size_t d;
    std::string force;
    const SuiteEstimator* est;
    int wheel;
  };
  std::vector<Job> all;
  for (std::size_t d = 0; d < suite.datasets.size(); ++d)
    for (const auto& e : suite.estimators) {
      const bool vehicle = !FindEstimator(e.name)->create;
      for (const auto& w : suite.wheels) {
        if (vehicle) {
          all.push_back({d, "sensors", &e, *WheelFromName(w)});
          continue;
        }
        for (const auto& f : suite.forces) all.push_back({d, f, &e, *WheelFromName(w)});
      }
    }
  std::vector<Job> jobs;
  for (std::size_t j = 0; j < all.size(); ++j)
    if (static_cast<int>(j % ro.shard_count) == ro.shard_index) jobs.push_back(all[j]);

  std::vector<DatasetSlot> slots(suite.datasets.size());
  for (const auto& j : jobs) ++slots[j.d].remaining;
  Progress progress(jobs.size(), ro.progress, ro.progress_every);
  // A job may start at most 64 per thread past the oldest unfinished one: the
  // sink writes in job order and holds whatever finished ahead of it.
  const std::size_t lookahead = 64 * static_cast<std::size_t>(ro.jobs);
  ParallelFor(jobs.size(), ro.jobs, [&](std::size_t j) {
    const Job& job = jobs[j];
    DatasetSlot& slot = slots[job.d];
    {
      const auto p = Acquire(slot, suite.datasets[job.d], suite.forces);
      JobResult r;
      r.dataset = suite.datasets[job.d].label;
      r.instance = suite.datasets[job.d].instance;
      r.instance_of = suite.datasets[job.d].instance_of;
      r.force = job.force;
      r.estimator = job.est->label;
      r.wheel = std::string(kWheelNames[job.wheel]);
      r.segments = p->ds.meta.segments;
      const auto truth = TrueMu(p->ds, job.wheel);
      const auto util = TrueUtilisation(p->ds, job.wheel);
      const auto near = TrueNearLimitShare(p->ds, job.wheel);
      const std::size_t n = p->ds.rows();
      r.samples.resize(n);
      r.timing.samples = n;
      const auto& t = p->ds.Get("t");
      const auto inst = InstantUtilisation(p->ds, job.wheel);
      const std::vector<double>* speed = p->ds.Find("true_vx");
      if (!speed) speed = p->ds.Find("vx");
      std::vector<double> used;  // friction in use from the estimator's input (empty: none)
      const std::vector<double> car = CarBound(p->ds);
      auto record = [&](std::size_t i, const MuEstimate& e) {
        r.samples[i] = {t[i], e.mu, e.mu_lower, e.mu_upper, e.status, truth[i], util[i], e.fresh, e.mean_force_error_n, near[i]};
        SampleRecord& x = r.samples[i];
        x.road_state = static_cast<signed char>(RoadStateIndex(e));
        x.road_change = e.road_change;
        x.claim_check = e.claim_check;
        x.car_bound = static_cast<float>(car[i]);
        if (e.road_p) {
          x.has_p = true;
          for (int c = 0; c < kRoadClasses; ++c) x.p[static_cast<std::size_t>(c)] = static_cast<float>((*e.road_p)[static_cast<std::size_t>(c)]);
        }
        if (!inst.empty()) x.true_use = static_cast<float>(inst[i]);
        if (speed) x.speed_mps = static_cast<float>((*speed)[i]);
        if (!used.empty() && std::isfinite(used[i])) {
          x.mu_used = static_cast<float>(used[i]);
          x.warning = GripMarginOf(e, used[i], GripOptions{}.warn_share).warning;
        }
      };
      if (job.force == "sensors") {
        const int wheel = job.wheel;
        const std::function<std::unique_ptr<FilterMuEstimator>()> make = [&] {
          auto est = CreateVehicleEstimator(job.est->name, job.est->options);
          est->Reset(p->ds.meta.vehicle);
          return est;
        };
        TimeRuns(make, p->sensors, [wheel](const auto& all4) -> const MuEstimate& { return all4[wheel]; }, ro.repetitions,
                 ro.repeat_updates, r.timing, record);
      } else {
        const auto& states = p->forces.at(job.force);
        const auto samples = TireSamplesFromStates(p->ds, states, job.wheel);
        bool has_fx = false;
        for (const auto& st : states) has_fx = has_fx || std::isfinite(st.tires[static_cast<std::size_t>(job.wheel)].fx_n);
        if (const EstimatorInfo* info = FindEstimator(job.est->name)) r.not_run = MissingInputs(*info, samples, has_fx, job.est->options);
        // A wheel the source has nothing for (a log with front-left hub
        // forces only, for its other wheels) is not run, and listed as such.
        if (r.not_run.empty() && std::none_of(samples.begin(), samples.end(), [](const TireSample& s) {
              return std::isfinite(s.fy_n) && std::isfinite(s.fz_n) && std::isfinite(s.alpha_rad);
            }))
          r.not_run = fmt::format("no {} forces for wheel {} in this dataset (its columns are missing or empty)", job.force,
                                  kWheelNames[static_cast<std::size_t>(job.wheel)]);
        if (!r.not_run.empty()) r.samples.clear();  // nothing to score
        if (r.not_run.empty()) {
          // The samples carry the longitudinal force already (GripFx with the
          // default shares, core/force_source.h).
          used.assign(samples.size(), kNaN);
          for (std::size_t i = 0; i < samples.size(); ++i)
            if (const auto u = MuUsed(samples[i].fy_n, samples[i].fx_n, samples[i].fz_n)) used[i] = *u;
        }
        if (r.not_run.empty()) {
          r.timing.observer_ns = p->observer_ns.at(job.force);
          r.timing.observer_cpu_ns = p->observer_cpu_ns.at(job.force);
          const std::function<std::unique_ptr<MuEstimator>()> make = [&] { return CreateEstimator(job.est->name, job.est->options); };
          TimeRuns(make, samples, [](const MuEstimate& e) -> const MuEstimate& { return e; }, ro.repetitions, ro.repeat_updates, r.timing,
                   record);
        }
      }
      sink(j, std::move(r));
    }
    Release(slot);
    progress.Done();
  }, lookahead);
  return jobs.size();
}

std::vector<JobResult> RunSuite(const Suite& suite, const RunOptions& ro) {
  std::vector<JobResult> out;
  std::mutex mu;
  std::vector<std::pair<std::size_t, JobResult>> got;
  RunSuite(suite, ro, [&](std::size_t i, JobResult&& r) {
    std::lock_guard<std::mutex> lock(mu);
    got.emplace_back(i, std::move(r));
  });
  std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [i, r] : got) out.push_back(std::move(r));
  return out;
}

}  // namespace mubench
