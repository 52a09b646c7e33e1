#include "benchmarks/harness/ranking.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <iterator>
#include <limits>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/rank_tests.h"
#include "benchmarks/harness/results_schema.h"
#include "core/quantile.h"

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

bool RankRow::SharesGroupWith(const RankRow& o) const {
  for (std::size_t c : groups)
    if (std::find(o.groups.begin(), o.groups.end(), c) != o.groups.end()) return true;
  return false;
}

std::pair<double, double> RankRow::coverage_interval() const { return WilsonInterval(covered, windows); }

namespace {

using J = nlohmann::ordered_json;

// A job's place in the suite: dataset, instance, wheel (the blocks of the tests).
struct Block {
  std::string dataset, instance, wheel;
  std::string key() const { return dataset + "\x1f" + instance + "\x1f" + wheel; }
};

Block BlockOf(const J& j) {
  // An instance's block is its entry's (instance_of), then the instance.
  const auto inst = NumberAt(j, "instance");
  const std::string of = StringAt(j, "instance_of", "");
  return {of.empty() ? StringAt(j, key::kDataset, "?") : of, inst ? fmt::format("{}", *inst) : "0", StringAt(j, key::kWheel, "?")};
}

struct RowData {
  std::map<std::string, double> score;      ///< by block key, scored jobs only
  std::map<std::string, Block> block;       ///< by block key
  std::map<std::string, std::string> hash;  ///< answers hash by block key, every job
  std::vector<double> ranks;                ///< its rank among the table's rows, per scored job
};

}  // namespace

std::string AnswersHash(const std::vector<SampleRecord>& samples) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= static_cast<std::uint64_t>(v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  auto q = [](const std::optional<double>& v) -> std::int64_t {
    if (!v || !std::isfinite(*v)) return std::numeric_limits<std::int64_t>::min();
    return static_cast<std::int64_t>(std::llround(*v * 1e6));
  };
  for (const auto& x : samples) {
    mix(static_cast<std::int64_t>(x.status));
    mix(q(x.mu));
    mix(q(x.mu_lower));
    mix(q(x.mu_upper));
  }
  return fmt::format("{:016x}", h);
}

std::string EntryOf(const J& job) {
  const std::string of = StringAt(job, "instance_of", "");
  return of.empty() ? StringAt(job, key::kDataset, "?") : of;
}

const char* ForceTableKey(ForceTable t) {
  return t == ForceTable::kProduction ? "production" : t == ForceTable::kMeasured ? "measured" : "truth";
}

std::vector<RankRow> Rank(const nlohmann::ordered_json& results) { return Rank(results, nullptr); }

std::vector<RankRow> Rank(const nlohmann::ordered_json& results, const JobFilter& keep) {
  std::map<std::pair<std::string, std::string>, RankRow> rows;
  std::map<std::pair<std::string, std::string>, RowData> data;
  if (results.is_object() && results.contains(key::kJobs) && results[key::kJobs].is_array())
    for (const auto& j : results[key::kJobs]) {
      if (keep && !keep(j)) continue;
      const JobMetrics m = ReadJobMetrics(j);
      RankRow& r = rows[{m.estimator, m.force}];
      RowData& d = data[{m.estimator, m.force}];
      r.estimator = m.estimator;
      r.force = m.force;
      r.table = ForceTableOf(m.force);
      ++r.jobs;
      const Block b = BlockOf(j);
      d.block[b.key()] = b;
      d.hash[b.key()] = StringAt(j, "answers_hash", "");
      if (std::isfinite(m.score)) d.score[b.key()] = m.score, ++r.n_jobs;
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
  std::vector<RankRow> out;
  for (const ForceTable table : kForceTables) {
    std::vector<std::pair<std::string, std::string>> keys;
    for (const auto& [k, r] : rows)
      if (r.table == table) keys.push_back(k);
    if (keys.empty()) continue;
    // Each job's ranks among the table's rows that ran it (ties share the mean rank).
    std::map<std::string, std::vector<std::pair<double, std::size_t>>> by_block;
    for (std::size_t i = 0; i < keys.size(); ++i)
      for (const auto& [b, v] : data[keys[i]].score) by_block[b].push_back({v, i});
    for (auto& [b, list] : by_block) {
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& c) { return a.first > c.first; });
      for (std::size_t x = 0; x < list.size();) {
        std::size_t y = x;
        while (y + 1 < list.size() && list[y + 1].first == list[x].first) ++y;
        for (std::size_t z = x; z <= y; ++z) data[keys[list[z].second]].ranks.push_back(0.5 * static_cast<double>(x + y) + 1.0);
        x = y + 1;
      }
    }
    // The order's key: the mean score where every row ran the same jobs, else
    // the mean over the jobs all of them ran, else the mean rank.
    bool same_jobs = true;
    std::set<std::string> common;
    for (const auto& [b, v] : data[keys[0]].score) common.insert(b);
    for (std::size_t i = 1; i < keys.size(); ++i) {
      std::set<std::string> mine, both;
      for (const auto& [b, v] : data[keys[i]].score) mine.insert(b);
      same_jobs = same_jobs && mine == common;
      std::set_intersection(common.begin(), common.end(), mine.begin(), mine.end(), std::inserter(both, both.end()));
      common = std::move(both);
    }
    std::map<std::pair<std::string, std::string>, double> order_key;
    for (const auto& k : keys) {
      const RowData& d = data[k];
      double key_value = -INFINITY;
      if (!d.score.empty()) {
        if (same_jobs) {
          key_value = *rows[k].score.value();
        } else if (!common.empty()) {
          double sum = 0;
          for (const auto& b : common) sum += d.score.at(b);
          key_value = sum / static_cast<double>(common.size());
        } else {
          double sum = 0;
          for (double x : d.ranks) sum += x;
          key_value = -sum / static_cast<double>(d.ranks.size());
        }
      }
      order_key[k] = key_value;
    }
    std::sort(keys.begin(), keys.end(), [&](const auto& a, const auto& b) {
      if (order_key[a] != order_key[b]) return order_key[a] > order_key[b];
      return a < b;
    });
    // Paired tests on common jobs, every pair of the table, Holm-corrected.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    std::vector<double> p;
    for (std::size_t a = 0; a < keys.size(); ++a)
      for (std::size_t b = a + 1; b < keys.size(); ++b) {
        std::vector<double> diff;
        for (const auto& [blk, v] : data[keys[a]].score) {
          const auto it = data[keys[b]].score.find(blk);
          if (it != data[keys[b]].score.end()) diff.push_back(v - it->second);
        }
        pairs.push_back({a, b});
        p.push_back(WilcoxonSignedRankP(diff));
      }
    const std::vector<double> adj = HolmAdjust(p);
    std::vector<std::pair<std::size_t, std::size_t>> different;
    for (std::size_t t = 0; t < pairs.size(); ++t)
      if (adj[t] < kRankAlpha) different.push_back(pairs[t]);
    const std::vector<std::vector<std::size_t>> groups = CompactLetterGroups(keys.size(), different);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      RankRow r = rows[keys[i]];
      const RowData& d = data[keys[i]];
      r.rank = static_cast<int>(i) + 1;
      r.groups = groups[i];
      r.rank_group.clear();
      for (std::size_t c : groups[i]) r.rank_group += GroupName(c);
      if (!d.ranks.empty()) r.median_rank = Quantile(d.ranks, 0.5);
      std::vector<NestedValue> nested;
      for (const auto& [b, v] : d.score) nested.push_back({d.block.at(b).dataset, d.block.at(b).instance, d.block.at(b).wheel, v});
      r.score_ci95 = HierarchicalBootstrapCi(nested);
      // The same answers as a row above it: the same jobs, the same answers in each.
      for (std::size_t a = 0; a < i; ++a) {
        const RowData& o = data[keys[a]];
        bool same = o.hash.size() == d.hash.size();
        for (const auto& [b, h] : d.hash) {
          if (!same) break;
          const auto it = o.hash.find(b);
          same = it != o.hash.end() && !h.empty() && it->second == h;
        }
        if (same) {
          r.same_answers_as = keys[a].second == r.force ? keys[a].first : keys[a].first + " on " + keys[a].second;
          break;
        }
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

J RowsJson(const std::vector<RankRow>& rows) {
  J a = J::array();
  auto num = [](double v) { return std::isfinite(v) ? J(v) : J(nullptr); };
  for (const auto& r : rows) {
    J o;
    o["estimator"] = r.estimator;
    o["forces"] = r.force;
    o["table"] = ForceTableKey(r.table);
    o["rank"] = r.rank;
    o["n_jobs"] = r.n_jobs;
    o["score"] = r.score.value() ? J(*r.score.value()) : J(nullptr);
    o["score_ci95"] = J::array({num(r.score_ci95.first), num(r.score_ci95.second)});
    o["rank_group"] = r.rank_group;
    o["same_answers_as"] = r.same_answers_as.empty() ? J(nullptr) : J(r.same_answers_as);
    o["median_rank"] = num(r.median_rank);
    a.push_back(std::move(o));
  }
  return a;
}

SplitHalfStability StabilityOf(const J& results) {
  // Per row: the sum and count of its scores on each half (JobMetrics alone:
  // no bootstrap or tests are needed for a mean).
  struct Halves {
    double sum[2] = {0, 0};
    std::size_t n[2] = {0, 0};
  };
  std::map<std::pair<std::string, std::string>, Halves> by_row;
  if (results.is_object() && results.contains(key::kJobs) && results[key::kJobs].is_array())
    for (const auto& j : results[key::kJobs]) {
      const JobMetrics m = ReadJobMetrics(j);
      if (!std::isfinite(m.score)) continue;
      // An instance is a whole number from 0 (a results file may hold anything: skip what is not).
      const double inst = NumberAt(j, "instance").value_or(0);
      if (!(inst >= 0 && inst < 1e9) || inst != std::floor(inst)) continue;
      const int half = static_cast<int>(static_cast<long long>(inst) % 2);
      Halves& h = by_row[{m.estimator, m.force}];
      h.sum[half] += m.score;
      ++h.n[half];
    }
  SplitHalfStability out;
  std::vector<double> all_a, all_b;
  std::map<ForceTable, std::pair<std::vector<double>, std::vector<double>>> per_table;
  auto rounded = [](double v) { return std::round(v * 10.0) / 10.0; };
  for (const auto& [k, h] : by_row) {
    if (!h.n[0] || !h.n[1]) continue;
    const double a = rounded(h.sum[0] / static_cast<double>(h.n[0])), b = rounded(h.sum[1] / static_cast<double>(h.n[1]));
    all_a.push_back(a);
    all_b.push_back(b);
    auto& t = per_table[ForceTableOf(k.second)];
    t.first.push_back(a);
    t.second.push_back(b);
  }
  out.rows = all_a.size();
  if (out.rows >= 2) out.tau_all = KendallTauB(all_a, all_b);
  for (const auto& [t, v] : per_table) {
    out.table_rows[t] = v.first.size();
    if (v.first.size() >= 2) out.tau[t] = KendallTauB(v.first, v.second);
  }
  return out;
}

J StabilityJson(const SplitHalfStability& s) {
  J o;
  auto num = [](double v) { return std::isfinite(v) ? J(v) : J(nullptr); };
  o["split"] = "even and odd instances";
  o["rows"] = s.rows;
  o["kendall_tau_b"] = num(s.tau_all);
  J t = J::object();
  for (const auto& [table, tau] : s.tau) t[ForceTableKey(table)] = {{"rows", s.table_rows.at(table)}, {"kendall_tau_b", num(tau)}};
  o["by_table"] = t;
  return o;
}

}  // namespace mubench
