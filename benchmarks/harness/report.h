#pragma once
// Run outputs (docs/metrics.md): results.json (schema-versioned, with
// provenance), leaderboard.md and .csv (ranked, overall and per road), SVG
// plots, and for the paper suite a table next to the seed's Tables I and II.
// Everything is rendered from the results JSON, so shards merge exactly.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/output.h"

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/results_schema.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"

namespace mubench {


/// A job's downsampled series for the plots (at most ~600 points):
/// [t, mu, mu_lower, true_mu, mu_upper], NaN where absent (null in JSON).
using SeriesPoint = std::array<double, 5>;
using JobSeries = std::vector<SeriesPoint>;
JobSeries SeriesOf(const JobResult& job);
/// A job's "series" as results.json stores it (a missing or malformed one: empty).
JobSeries SeriesFromJson(const nlohmann::ordered_json& series);
/// The mu-vs-time plot (SVG) of `jobs` (non-empty; one dataset and wheel)
/// with their series and the truth of the first; every label escaped.
std::string MuPlotSvg(const std::vector<const nlohmann::ordered_json*>& jobs, const std::vector<JobSeries>& data);

/// The series of a results file's jobs: inside it (read back from a file),
/// or kept apart by a run, compactly, until its results are written.
class SeriesSource {
 public:
  explicit SeriesSource(const nlohmann::ordered_json& results, const std::vector<JobSeries>* apart = nullptr)
      : results_(results), apart_(apart) {}
  JobSeries Get(std::size_t job_index) const;

 private:
  const nlohmann::ordered_json& results_;
  const std::vector<JobSeries>* apart_;
};

/// One job reduced to what results.json keeps of it: its metrics, its
/// timings and (with_series) its series; the samples can then be dropped.
nlohmann::ordered_json JobJson(const JobResult& job, bool with_series = true);
/// results.json content for a run (or one shard of it) from its reduced jobs,
/// in the shard's job order.
nlohmann::ordered_json BuildResults(const Suite& suite, nlohmann::ordered_json jobs, int shard_index, int shard_count);
/// results.json's keys before the jobs: schema, versions, suite, provenance
/// (with test_repeat_updates when above 1) and the datasets. The reference
/// workload follows the jobs (from the passes they timed).
nlohmann::ordered_json ResultsHeader(const Suite& suite, int shard_index, int shard_count, int repeat_updates = 1);
/// The same from whole jobs.
nlohmann::ordered_json BuildResults(const Suite& suite, const std::vector<JobResult>& jobs, int shard_index, int shard_count);
/// Checks that `r` is a complete results file a gate or a merge can trust:
/// the schema, a suite, a positive reference workload, at least one job, each
/// with its keys and numeric (or null) metrics; and, unless `shard_ok`, not a
/// single shard of several. InputError naming `where` and the key otherwise.
void ValidateResults(const nlohmann::ordered_json& r, const std::string& where, bool shard_ok = false);
/// Combines shard results into one (jobs in suite order); InputError when they do not fit.
nlohmann::ordered_json MergeResults(const std::vector<nlohmann::ordered_json>& shards);
/// The leaderboard as markdown (what `mubench run` prints).
std::string LeaderboardMarkdown(const nlohmann::ordered_json& results);
/// What `run` and `merge` print: each table's top `top` rows (rank, group,
/// estimator, forces, n, score and interval), the ranking's stability and
/// where the full tables are (`folder`); labels made safe for a terminal.
std::string TerminalSummary(const nlohmann::ordered_json& results, const std::string& folder, std::size_t top = 5);
std::string LeaderboardMarkdown(const nlohmann::ordered_json& results, const SeriesSource& series);
/// Writes results.json, leaderboard.md, leaderboard.csv and plots/ into the
/// output folder and swaps it into place (core/output.h: the folder is checked
/// when `out` is made, before any work, and replaced only if mubench wrote it).
void WriteRunFolder(const nlohmann::ordered_json& results, OutputFolder& out);
/// The same into `dir` (refused unless empty, absent or a results folder, or `force`).
void WriteRunFolder(const nlohmann::ordered_json& results, const std::string& dir, bool force = false);

/// Writes a run's folder while its jobs finish, holding only what the
/// leaderboard needs of each (its metrics): results.json job by job in job
/// order (a job that finishes early waits for the ones before it), a
/// dataset's plots once its last job is written (jobs are grouped by dataset),
/// the pooled timing, leaderboards, error bars and marker at the end. Memory
/// is the metrics of the jobs, not their series or samples.
class RunWriter {
 public:
  RunWriter(const Suite& suite, OutputFolder& out, int shard_index, int shard_count, int repeat_updates = 1);
  ~RunWriter();
  /// Thread-safe; each index of 0 .. N-1 once.
  void Add(std::size_t index, const JobResult& job);
  /// After the last job: writes the rest and commits the folder. Returns the
  /// results (jobs without series or raw timings) for printing.
  nlohmann::ordered_json Finish();
  /// The leaderboard Finish wrote (leaderboard.md).
  const std::string& leaderboard() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};


}  // namespace mubench
