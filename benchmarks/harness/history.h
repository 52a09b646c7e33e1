#pragma once
// Run history (docs/history.md): results.json files stored in SQLite, one row
// per run, job and metric; an estimator's metrics over commits; and a step
// check across commits in the manner of asv (airspeed velocity): the most
// recent change point of each series, from an L1 piecewise-constant fit with
// a penalty, flagged when the medians on its two sides differ by more than
// the metric's tolerance in the worse direction.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

/// The database's own schema (PRAGMA user_version and meta.schema_version);
/// a database of a newer version is refused, never misread.
inline constexpr int kHistorySchemaVersion = 1;
/// Where `history` and `report --db` look without --db.
inline constexpr const char* kDefaultHistoryDb = "results/history.sqlite";

struct HistoryRun {
  std::int64_t id = 0;
  std::string hash;           ///< SHA-256 of the canonical results JSON: what makes a run the same run
  std::string suite, schema, score_version;
  int schema_major = 0, score_major = 0;
  std::string commit;         ///< provenance.git_commit (abbreviated hash, or "unknown")
  std::string commit_date;    ///< provenance.git_commit_date (ISO 8601), "" before schema 3.2
  std::string run_date;       ///< provenance.date, when the run was made
  std::string host, build_type;
  double reference_workload_ns = 0;
  std::int64_t jobs = 0;
};

/// One metric of one job of one run (whole-job values only).
struct HistoryJobValue {
  std::int64_t run_id = 0;
  std::string dataset, force, estimator, wheel, metric;
  double value = 0;
};

/// The mean of a metric over an estimator x force source's jobs in one run.
struct HistoryMean {
  std::int64_t run_id = 0;
  std::string estimator, force;
  double mean = 0;
  int n = 0;
};

class HistoryDb {
 public:
  enum class Mode {
    kCreate,    ///< read-write; an absent file becomes an empty history
    kReadOnly,  ///< the file must exist and be a history
  };
  /// InputError when the file is not an SQLite database, not a mubench
  /// history, or of a newer schema version than this build knows.
  HistoryDb(const std::string& path, Mode mode);
  ~HistoryDb();
  HistoryDb(const HistoryDb&) = delete;
  HistoryDb& operator=(const HistoryDb&) = delete;

  struct Added {
    bool added = false;  ///< false: this run (same content hash) was there already
    std::int64_t run_id = 0;
    std::string hash;
    std::size_t jobs = 0, values = 0;
  };
  /// Stores a run (a results object ValidateResults accepted) in one
  /// transaction; `source` is where it came from (a path, for the record);
  /// `commit`, when not empty, replaces provenance.git_commit (a run of a
  /// build that could not read its commit).
  Added Add(const nlohmann::ordered_json& results, const std::string& source, const std::string& commit = "");

  /// Every run, optionally of one suite only, by id (order with OrderRuns).
  std::vector<HistoryRun> Runs(const std::string& suite = "") const;
  /// Whole-job values of the named metrics, every run.
  std::vector<HistoryJobValue> JobValues(const std::vector<std::string>& metrics) const;
  /// Means of `metric` per run, estimator and force source; "" for
  /// estimator or suite means all.
  std::vector<HistoryMean> Means(const std::string& metric, const std::string& estimator, const std::string& suite) const;
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

/// SHA-256 of the results' canonical form (keys sorted, no whitespace), so
/// the same run gives the same hash however its file was laid out.
std::string ResultsContentHash(const nlohmann::ordered_json& results);

/// `git rev-list --topo-order HEAD` in the working folder, newest first;
/// empty outside a git repository or without git.
std::vector<std::string> GitTopoOrder();
/// Runs oldest first: by position in `topo` (newest first, full or
/// abbreviated hashes) when every run's commit is found there, else by commit
/// date (the run's date where it has none); ties by run date, then id.
std::vector<HistoryRun> OrderRuns(std::vector<HistoryRun> runs, const std::vector<std::string>& topo);

/// The starts of the segments of the L1 piecewise-constant fit of `y` that
/// minimises sum |y_i - median(segment)| + penalty x (segments - 1); the
/// first start is 0. Exact (dynamic programming over every split).
std::vector<std::size_t> StepSegments(const std::vector<double>& y, double penalty);

struct StepRule {
  double tolerance = 0;           ///< a change smaller than this is never a step
  bool relative = false;          ///< tolerance is a share of the value before (times) rather than absolute (scores)
  bool higher_is_better = true;   ///< which direction is a regression
  /// Only a change point among the newest `recent` points counts (0: any):
  /// an older step was flagged while it was new, and an accepted one does not
  /// fail every later check.
  std::size_t recent = 5;
};

struct StepChange {
  bool found = false;        ///< a change point whose medians differ by more than the tolerance
  bool regression = false;   ///< ... in the worse direction
  std::size_t index = 0;     ///< first point after the change
  double before = 0, after = 0;  ///< medians of the segments before and after it
  double noise = 0, penalty = 0;
};
/// The most recent change point of `y` (oldest first): noise
/// sigma = 1.4826 median|y_i - y_{i-1}| / sqrt(2) (0 with fewer than 3
/// differences); penalty = tolerance (at the series' median for relative
/// rules) + 4 sigma; the fit of StepSegments; the start of its last segment
/// is the change point if its median and that of the nearest earlier segment
/// of at least two points (one-point segments are outliers; else the
/// previous segment) differ by more than the tolerance (relative: times
/// |before|). A lone outlier at the newest point cannot be told from a step
/// at the newest commit and is flagged; the next commit clears it.
StepChange DetectStep(const std::vector<double>& y, const StepRule& rule);

struct HistoryCheckResult {
  int exit_code = 0;   ///< 0 no step regression, 1 at least one
  std::string table;   ///< markdown: every step found, regressions first
  std::size_t series = 0;
  std::size_t commit_pairs = 0;  ///< distinct pairs of consecutive commits that some series compared (0: nothing compared)
};
/// Steps of every job's score, mae and bound_above_truth (the gate's
/// tolerances, gate.h) and per-sample time relative to the reference
/// workload (5 %), over commits (one point per commit: the median of its
/// runs), within one suite and one schema and score major version.
HistoryCheckResult CheckHistory(const HistoryDb& db, const std::vector<std::string>& topo);

/// An estimator's `metric` (mean over datasets and wheels) per run and force
/// source, ordered by OrderRuns, as markdown tables (one per suite and estimator).
std::string ShowHistory(const HistoryDb& db, const std::vector<std::string>& topo, const std::string& estimator,
                        const std::string& suite, const std::string& metric);

}  // namespace mubench
