#include "benchmarks/harness/runner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "core/dataset_io.h"
#include "core/error.h"
#include "core/force_source.h"
#include "core/sensor_sample.h"
#include "datasets/simulator.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

namespace mubench {

namespace {

Dataset Build(const SuiteDataset& d) {
  if (!d.file.empty()) return ReadDataset(d.file);
  SimulationConfig cfg;
  if (!d.vehicle.empty()) SelectVehicle(cfg, d.vehicle, "suite dataset " + d.label);
  if (!d.tire.empty()) SelectTire(cfg, d.tire, "suite dataset " + d.label);
  cfg.scenario = d.scenario;
  cfg.scenario_params = d.params;
  cfg.roads.clear();
  for (const auto& r : d.roads) cfg.roads.push_back(ParseRoadState(r, "suite dataset " + d.label));
  cfg.mode = d.mode == "continuous" ? RoadMode::kContinuous : d.mode == "concat" && d.roads.size() > 1 ? RoadMode::kConcat : RoadMode::kSingle;
  cfg.road_params = d.road_params;
  cfg.seed = d.seed;
  cfg.noise = d.noise;
  if (d.noise && d.noise_profile != "default") {
    cfg.sensors = SensorOptions::Profile(d.noise_profile, "suite dataset " + d.label);
    cfg.noise_profile = d.noise_profile;
  }
  for (const auto& [k, v] : d.vehicle_mismatch) cfg.vehicle_mismatch.Set(k, v, "suite dataset " + d.label);
  cfg.name = d.label;
  return Simulate(cfg);
}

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
  std::vector<SensorSample> sensors;
};

}  // namespace

std::vector<JobResult> RunSuite(const Suite& suite, const RunOptions& ro) {
  if (ro.jobs < 1) throw InputError("--jobs: expected at least 1");
  if (ro.shard_count < 1 || ro.shard_index < 0 || ro.shard_index >= ro.shard_count)
    throw InputError(fmt::format("--shard: expected I/N with 0 <= I < N, found {}/{}", ro.shard_index, ro.shard_count));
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

  // Datasets and observer outputs, once each (in parallel over datasets).
  std::vector<Prepared> prep(suite.datasets.size());
  {
    std::vector<char> needed(suite.datasets.size(), 0);
    for (const auto& j : jobs) needed[j.d] = 1;
    std::atomic<std::size_t> next{0};
    std::mutex err_mu;
    std::string error;
    auto work = [&] {
      for (std::size_t d; (d = next++) < prep.size();) {
        if (!needed[d]) continue;
        try {
          prep[d].ds = Build(suite.datasets[d]);
          prep[d].sensors = SensorSamples(prep[d].ds);
          for (const auto& f : suite.forces) {
            auto obs = CreateObserver(f);
            prep[d].forces[f] = RunObserver(*obs, prep[d].ds);
          }
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(err_mu);
          error = e.what();
        }
      }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < ro.jobs; ++t) threads.emplace_back(work);
    for (auto& t : threads) t.join();
    if (!error.empty()) throw InputError(error);
  }

  std::vector<JobResult> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex err_mu;
  std::string error;
  auto work = [&] {
    for (std::size_t j; (j = next++) < jobs.size();) try {
      const Job& job = jobs[j];
      const Prepared& p = prep[job.d];
      JobResult& r = results[j];
      r.dataset = suite.datasets[job.d].label;
      r.force = job.force;
      r.estimator = job.est->label;
      r.wheel = std::string(kWheelNames[job.wheel]);
      r.segments = p.ds.meta.segments;
      const auto truth = TrueMu(p.ds, job.wheel);
      const auto util = TrueUtilisation(p.ds, job.wheel);
      const auto near = TrueNearLimitShare(p.ds, job.wheel);
      const std::size_t n = p.ds.rows();
      r.samples.reserve(n);
      r.latency_ns.reserve(n);
      const auto& t = p.ds.Get("t");
      auto record = [&](std::size_t i, const MuEstimate& e, double ns) {
        r.samples.push_back({t[i], e.mu, e.mu_lower, e.mu_upper, e.status, truth[i], util[i], e.fresh, e.mean_force_error_n, near[i]});
        r.latency_ns.push_back(ns);
      };
      using Clock = std::chrono::steady_clock;
      if (job.force == "sensors") {
        auto est = CreateVehicleEstimator(job.est->name, job.est->options);
        est->Reset(p.ds.meta.vehicle);
        for (std::size_t i = 0; i < n; ++i) {
          const auto t0 = Clock::now();
          const auto all4 = est->Update(p.sensors[i]);
          const auto t1 = Clock::now();
          record(i, all4[job.wheel], std::chrono::duration<double, std::nano>(t1 - t0).count());
        }
      } else {
        auto est = CreateEstimator(job.est->name, job.est->options);
        const auto samples = TireSamplesFromStates(p.ds, p.forces.at(job.force), job.wheel);
        for (std::size_t i = 0; i < n; ++i) {
          const auto t0 = Clock::now();
          const MuEstimate e = est->Update(samples[i]);
          const auto t1 = Clock::now();
          record(i, e, std::chrono::duration<double, std::nano>(t1 - t0).count());
        }
      }
      const std::size_t k = ++done;
      if (ro.progress) std::fprintf(stderr, "\r[%zu/%zu] %s", k, jobs.size(), k == jobs.size() ? "\n" : "");
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(err_mu);
      error = e.what();
    }
  };
  std::vector<std::thread> threads;
  for (int th = 0; th < ro.jobs; ++th) threads.emplace_back(work);
  for (auto& th : threads) th.join();
  if (!error.empty()) throw InputError(error);
  return results;
}

}  // namespace mubench
