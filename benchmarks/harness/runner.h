#pragma once
// Runs a suite: every dataset x force source x estimator x wheel is a job;
// jobs run on `jobs` threads and each job's result depends only on its inputs,
// so a parallel run equals a serial one (timings aside). Results stream: each
// finished job goes to a sink (which reduces it to its metrics), and a
// dataset with its observers' outputs is built when its first job starts and
// freed after its last, so memory is bounded by the jobs in flight, not by the
// suite's size.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/harness/suite.h"
#include "benchmarks/harness/timing.h"
#include "core/dataset.h"
#include "core/mu_estimator.h"

namespace mubench {

struct SampleRecord {
  double t;
  std::optional<double> mu, mu_lower, mu_upper;
  MuStatus status;
  double true_mu;       ///< NaN where unknown
  double utilisation;   ///< true combined utilisation, peak over the last 2000 samples (NaN unknown)
  bool fresh;
  std::optional<double> force_error_n;
  double near_limit = NAN;  ///< share of the last 2000 samples above 0.9 utilisation (NaN unknown)
  // Road state and grip margin (benchmarks/harness/road_metrics.h).
  signed char road_state = -1;     ///< RoadStateIndex of the estimate (-1 none)
  bool road_change = false;        ///< the estimator's change test fired and was confirmed
  bool has_p = false;              ///< p holds the estimator's road-state probabilities
  std::array<float, kRoadClasses> p{};
  float true_use = NAN;            ///< instantaneous true combined utilisation (NaN unknown)
  float speed_mps = NAN;           ///< vehicle speed (true_vx, else vx; NaN unknown)
  float mu_used = NAN;             ///< friction in use from the estimator's input forces (NaN unknown)
  bool warning = false;            ///< grip warning: mu_used >= warn_share mu_lower
  ClaimCheck claim_check = ClaimCheck::kKept;  ///< what the claim guard did (estimators/claim_guard.h)
  /// The car's bound on this sample: sqrt(ax^2 + ay^2) / g - kCarBoundMargin
  /// from the dataset's accelerometers (NaN without them).
  float car_bound = NAN;
};

/// The margin the car-level check allows for the accelerometers' noise and
/// bias (g): 0.05 g is 0.49 m/s^2, twice the realistic profile's largest
/// bias with its drift x3 (docs/metrics.md, "Claims and the car's bound").
inline constexpr double kCarBoundMargin = 0.05;
/// The car's bound per row: sqrt(ax^2 + ay^2) / g - kCarBoundMargin (NaN
/// where the dataset has no ax or ay).
std::vector<double> CarBound(const Dataset& ds);
/// Checks a suite dataset without building it (its file and map, or its
/// simulation's names, parameters, written vehicle and sample count):
/// RunSuite calls it for every dataset before the first job.
void CheckSuiteDataset(const SuiteDataset& d);

struct JobResult {
  std::string dataset, force, estimator, wheel;
  int instance = 0;         ///< the dataset's instance (suite key `instances`)
  std::string instance_of;  ///< the entry it is an instance of (empty: no instances)
  std::vector<Segment> segments;
  std::vector<SampleRecord> samples;
  JobTiming timing;
  /// Why the job did not run (its estimator's inputs are missing from this
  /// tire and source: estimators/registry.h, MissingInputs); empty: it ran.
  std::string not_run;
};

struct RunOptions {
  int jobs = 1;
  int shard_index = 0, shard_count = 1;  ///< run every shard_count-th job from shard_index
  bool progress = false;                 ///< progress bar on stderr (a terminal)
  std::size_t progress_every = 0;        ///< without the bar: a line on stderr every this many jobs (0: none)
  int repetitions = 1;                   ///< times each job's estimator is timed (the first run gives the results)
  /// A test of the gate only (mubench run --test-repeat-updates): every
  /// update is done this many times, by twin estimators fed the same inputs
  /// inside the timed blocks, so the code is that many times slower; results
  /// are unchanged and results.json says so (provenance.test_repeat_updates).
  int repeat_updates = 1;
};

/// A suite dataset entry's data: its file read, or its simulation (with an
/// instance's own noise seed, speed, path, roads' mu, tire shape and vehicle
/// description, suite.h InstanceOf).
Dataset BuildSuiteDataset(const SuiteDataset& d);

/// Runs the suite's jobs (of this shard) and hands each finished one to
/// `sink` with its index in the shard's job order; the sink runs on the worker
/// threads, for different indices concurrently. Returns the number of jobs.
std::size_t RunSuite(const Suite& suite, const RunOptions& options, const std::function<void(std::size_t, JobResult&&)>& sink);
/// The same, every job kept with its samples (tests and small suites).
std::vector<JobResult> RunSuite(const Suite& suite, const RunOptions& options);

/// Peak true combined utilisation sqrt(Fx^2 + Fy^2) / (mu Fz) of a wheel over
/// the last 2000 samples (a window's worth), per sample; NaN where the
/// dataset has no true forces.
std::vector<double> TrueUtilisation(const Dataset& ds, int wheel);
/// Share of the last 2000 samples whose true combined utilisation exceeded
/// `level`, per sample (NaN without true forces).
std::vector<double> TrueNearLimitShare(const Dataset& ds, int wheel, double level = 0.9);

}  // namespace mubench
