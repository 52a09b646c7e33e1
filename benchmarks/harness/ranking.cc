#include "benchmarks/harness/ranking.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/results_schema.h"

namespace mubench {

ForceTable ForceTableOf(const std::string& force) {
  if (force == "truth") return ForceTable::kTruth;
  if (force == "measured") return ForceTable::kMeasured;
  return ForceTable::kProduction;
}

const char* ForceTableTitle(ForceTable t) {
  switch (t) {
    case ForceTable::kProduction: return "Production force sources (observers from the car's sensors; vehicle-level estimators)";
    case ForceTable::kMeasured: return "Instrumented hubs (`measured` forces)";
    case ForceTable::kTruth: return "Oracle reference (`truth` forces)";
  }
  return "";
}

std::optional<double> RankRow::coverage() const {
  if (!windows) return std::nullopt;
  return static_cast<double>(covered) / static_cast<double>(windows);
}

std::pair<double, double> RankRow::coverage_interval() const { return WilsonInterval(covered, windows); }

std::vector<RankRow> Rank(const nlohmann::ordered_json& results) {
  std::map<std::pair<std::string, std::string>, RankRow> rows;
  if (results.is_object() && results.contains(key::kJobs) && results[key::kJobs].is_array())
    for (const auto& j : results[key::kJobs]) {
      const JobMetrics m = ReadJobMetrics(j);
      RankRow& r = rows[{m.estimator, m.force}];
      r.estimator = m.estimator;
      r.force = m.force;
      r.table = ForceTableOf(m.force);
      ++r.jobs;
      r.score.Add(std::isfinite(m.score) ? std::optional<double>(m.score) : std::nullopt);
      r.interval_score.Add(m.interval_score);
      r.is_width.Add(m.is_width);
      r.is_below.Add(m.is_below);
      r.is_above.Add(m.is_above);
      r.mae.Add(m.mae);
      r.availability.Add(m.availability);
      r.bound_above_truth.Add(m.bound_above_truth);
      r.pinball_lower.Add(m.pinball_lower);
      r.road_class_rps.Add(m.road_class_rps);
      r.interval_width.Add(m.interval_width);
      if (m.coverage && m.windows) {
        r.windows += m.windows;
        r.covered += static_cast<std::size_t>(std::llround(*m.coverage * static_cast<double>(m.windows)));
      }
    }
  std::vector<RankRow> v;
  for (auto& [k, r] : rows) v.push_back(r);
  auto table_index = [](ForceTable t) { return static_cast<int>(t); };
  std::sort(v.begin(), v.end(), [&](const RankRow& a, const RankRow& b) {
    if (a.table != b.table) return table_index(a.table) < table_index(b.table);
    const auto sa = a.score.value(), sb = b.score.value();
    if (sa.has_value() != sb.has_value()) return sa.has_value();
    if (sa && *sa != *sb) return *sa > *sb;
    return std::tie(a.estimator, a.force) < std::tie(b.estimator, b.force);
  });
  int rank = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i == 0 || v[i].table != v[i - 1].table) rank = 0;
    v[i].rank = ++rank;
  }
  return v;
}

}  // namespace mubench
