#pragma once
// The one ranking of a results file (docs/metrics.md, "Leaderboards"), shared
// by leaderboard.md and the dashboard: a row per estimator and force source,
// its score the mean of its jobs' scores, ranked within its table.
// The headline table holds the force sources a production car has (the
// observers `linear_kf`, `ekf`, `ukf`, `load_transfer`, any other observer,
// and the vehicle-level estimators, force `sensors`); `measured`
// (instrumented wheel hubs) has its own table, and `truth` forces one of their
// own as the oracle reference.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
  RowMean score, interval_score, is_width, is_below, is_above, mae, availability, bound_above_truth, pinball_lower, road_class_rps,
      interval_width;
  std::size_t windows = 0, covered = 0;  ///< coverage pooled over the jobs' windows
  std::optional<double> coverage() const;
  /// The pooled coverage's 95 % Wilson interval.
  std::pair<double, double> coverage_interval() const;
};

/// Every row of `results` (its "jobs"), ranked within each table: by mean
/// score, a row without a scored job last, ties by estimator then force.
/// Rows come table by table (kForceTables order), each in rank order.
std::vector<RankRow> Rank(const nlohmann::ordered_json& results);

}  // namespace mubench
