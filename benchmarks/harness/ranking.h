#pragma once
// The one ranking of a results file (docs/metrics.md, "Leaderboards"), shared
// by leaderboard.md and the dashboard: a row per estimator and force source,
// its score the mean of its jobs' scores, ranked within its table.
// The headline table holds the force sources a production car has (the
// observers `linear_kf`, `ekf`, `ukf`, `load_transfer`, any other observer,
// and the vehicle-level estimators, force `sensors`); `measured`
// (instrumented wheel hubs) has its own table, and `truth` forces one of their
// own as the oracle reference.
#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/harness/runner.h"

namespace mubench {

enum class ForceTable { kProduction, kMeasured, kTruth };
inline constexpr ForceTable kForceTables[] = {ForceTable::kProduction, ForceTable::kMeasured, ForceTable::kTruth};
ForceTable ForceTableOf(const std::string& force);
/// The table's heading in the leaderboard.
const char* ForceTableTitle(ForceTable t);

/// A mean over the jobs that have the value.
struct RowMean {
  double sum = 0;
  std::size_t n = 0;
  void Add(const std::optional<double>& v) {
    if (v) sum += *v, ++n;
  }
  std::optional<double> value() const { return n ? std::optional<double>(sum / static_cast<double>(n)) : std::nullopt; }
};

struct RankRow {
  std::string estimator, force;
  ForceTable table = ForceTable::kProduction;
  int rank = 0;             ///< within its table, from 1
  std::size_t jobs = 0;     ///< jobs of the row (scored or not)
  std::size_t n_jobs = 0;   ///< jobs with a score
  std::pair<double, double> score_ci95{NAN, NAN};  ///< hierarchical bootstrap interval of the mean score
  double median_rank = NAN;  ///< median over its jobs of its rank among the table's rows that ran the job
  std::string rank_group;    ///< compact letter display: rows sharing a letter were not separated
  std::vector<std::size_t> groups;  ///< the same as group numbers (rank_tests.h GroupName)
  /// The two rows share a group: no test separated them.
  bool SharesGroupWith(const RankRow& o) const;
  std::string same_answers_as;  ///< the row above with the same answers at every sample of every job ("" none)
  RowMean score, interval_score, is_width, is_below, is_above, mae, availability, bound_above_truth, pinball_lower, road_class_rps,
      interval_width;
  std::size_t windows = 0, covered = 0;  ///< coverage pooled over the jobs' windows
  std::optional<double> coverage() const;
  /// The pooled coverage's 95 % Wilson interval.
  std::pair<double, double> coverage_interval() const;
};

/// Every row of `results` (its "jobs"), ranked within each table, with its
/// evidence (docs/metrics.md, "Rank groups"). Order: by mean score where the
/// table's rows ran the same jobs; else by mean score over the jobs every row
/// of the table ran (so skipping hard jobs cannot raise a rank), or, with no
/// such job, by mean rank per job. A row without a scored job comes last;
/// ties by estimator then force. Groups: every pair of the table's rows is
/// compared on the jobs both ran (a job: dataset, instance, wheel) by the
/// two-sided Wilcoxon signed-rank test of their score differences, Holm-
/// corrected over the table's pairs at alpha = kRankAlpha. Rows come table by
/// table (kForceTables order), each in rank order.
std::vector<RankRow> Rank(const nlohmann::ordered_json& results);
/// The same over the jobs `keep` accepts (e.g. one dataset's).
using JobFilter = std::function<bool(const nlohmann::ordered_json& job)>;
std::vector<RankRow> Rank(const nlohmann::ordered_json& results, const JobFilter& keep);

/// A job's dataset entry: the entry it is an instance of, else its dataset.
std::string EntryOf(const nlohmann::ordered_json& job);

/// How far a ranking holds on other data: Kendall's tau-b between the
/// ranking of the rows on the even instances (0, 2, 4...) and on the odd
/// ones (1, 3, 5...), each row's mean score rounded to 0.1 (the
/// leaderboard's precision: rows that differ by less are tied), over the
/// rows with scored jobs in both halves: over all of them (`tau_all`) and
/// within each table (`tau`, tables of 2 rows or more). NaN where no row has
/// both halves (a suite without instances).
struct SplitHalfStability {
  std::size_t rows = 0;
  double tau_all = NAN;
  std::map<ForceTable, double> tau;
  std::map<ForceTable, std::size_t> table_rows;
};
SplitHalfStability StabilityOf(const nlohmann::ordered_json& results);
nlohmann::ordered_json StabilityJson(const SplitHalfStability& s);
/// "production", "measured" or "truth".
const char* ForceTableKey(ForceTable t);

inline constexpr double kRankAlpha = 0.05;

/// The rows as results.json keeps them ("rows").
nlohmann::ordered_json RowsJson(const std::vector<RankRow>& rows);

/// A job's answers as one number: every sample's status and mu, mu_lower,
/// mu_upper rounded to 1e-6 (FNV-1a, hex). Two jobs with the same hash gave
/// the same answers to 1e-6.
std::string AnswersHash(const std::vector<SampleRecord>& samples);

}  // namespace mubench
