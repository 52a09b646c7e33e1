#pragma once
// What an estimate costs (docs/metrics.md, "Timing"): per job, the compute of
// every update (per_sample_ns), the observer's share of two-stage jobs, and
// each solve (a window's fit with its excitation test and bound, or an online
// estimator's assessment: the updates a user waits on) with the fit alone
// apart; pooled per estimator and force source across a suite's jobs, since
// one job has only a few solves. Every job is timed `repetitions` times (the
// first run's estimates are the results; the repetitions only time), so that
// the gate can test a slowdown for significance (benchmarks/harness/gate.h).
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

struct TimingRun {
  double compute_ns = 0;      ///< every Update of the job, wall clock
  double compute_cpu_ns = 0;  ///< the same on the thread's CPU clock
  std::vector<double> solve_ns, fit_ns;  ///< per solve, wall clock (fit_ns: solves that fit)
  std::vector<double> solve_cpu_ns;      ///< the solves SolveTimer sampled, thread CPU clock (core/stopwatch.h)
  /// One pass of the reference workload right after this repetition, on the
  /// same thread (wall and CPU clock): the machine as this repetition saw it.
  double reference_ns = 0, reference_cpu_ns = 0;
};

struct JobTiming {
  std::size_t samples = 0;
  /// The observer's Update calls over the whole dataset for this job's force
  /// source, on samples built beforehand (ns, wall and thread CPU clock); 0
  /// for vehicle-level estimators, whose filters are in compute_ns.
  double observer_ns = 0, observer_cpu_ns = 0;
  std::vector<TimingRun> runs;  ///< one per repetition
};

/// One pass of the reference workload: a fixed piece of the estimators' own
/// work (200 cost evaluations of a 2000-sample Dugoff window), timed on both
/// clocks. The runner times one after every repetition of every job, so the
/// gate divides each repetition's times by the reference the same thread
/// measured at the same moment.
struct ReferencePass {
  double wall_ns = 0, cpu_ns = 0;
};
ReferencePass TimeReferencePass();

/// The reference workload of a run: the medians of the passes its jobs
/// timed (jobs' timing.reference_ns and reference_cpu_ns, TimingPools);
/// passes = 0 when the jobs have none (results before schema 3.4).
struct ReferenceSummary {
  double wall_ns = 0, cpu_ns = 0;
  std::size_t passes = 0;
};

/// The raw timings of a job as stored in results.json (`timing`), and the
/// job's summary fields (per_sample_ns, observer_ns_per_sample,
/// end_to_end_ns_per_sample, solves, solve_p50/p99/max_ns, fit_p50/p99/max_ns)
/// added to `job`.
void AddJobTiming(const JobTiming& t, nlohmann::ordered_json& job);
/// Timing pooled per (estimator, force) over the jobs of a results file: the
/// statistics of each repetition (its solves pooled across jobs) and their
/// medians. Recomputed from the jobs' raw timings, so merged shards pool too.
nlohmann::ordered_json PooledTiming(const nlohmann::ordered_json& jobs);

/// Solve or fit times pooled across jobs: exact while every part came as its
/// values, a histogram (2.2 % buckets, exact maximum) once one came as a
/// histogram (a job with more than 256 solves per repetition stores one).
class TimeSet {
 public:
  void Add(const nlohmann::ordered_json& part);
  double Quantile(double q) const;
  double max() const { return max_; }
  std::size_t count() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  std::vector<double> raw_;
  std::map<int, std::size_t> hist_;
  double max_ = 0;
  std::size_t count_ = 0;
};

/// The same, one job at a time (a run that streams its jobs).
class TimingPools {
 public:
  void Add(const nlohmann::ordered_json& job);
  nlohmann::ordered_json Rows() const;
  /// The reference passes of every job added.
  ReferenceSummary Reference() const;

 private:
  struct Pool {
    std::size_t jobs = 0, samples = 0, solves = 0;
    double observer_ns = 0, observer_cpu_ns = 0;
    bool cpu = true;                              // every job had CPU timings
    std::vector<double> compute, compute_cpu;     // per repetition
    std::vector<TimeSet> solve, fit, solve_cpu;   // per repetition
    std::vector<std::vector<double>> reference_cpu;  // per repetition, the jobs' passes
  };
  std::map<std::pair<std::string, std::string>, Pool> pools_;
  std::vector<std::pair<std::string, std::string>> order_;
  std::vector<double> reference_wall_, reference_cpu_;  // every job's passes
};

}  // namespace mubench
