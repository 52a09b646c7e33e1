#include "benchmarks/harness/gate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "benchmarks/harness/mann_whitney.h"
#include "benchmarks/harness/rank_tests.h"
#include "benchmarks/harness/results_schema.h"
#include "core/friction_range.h"
#include "core/text_escape.h"
#include "benchmarks/harness/report.h"
#include "core/quantile.h"

namespace mubench {

namespace {
using J = nlohmann::ordered_json;
std::string Key(const J& j) {
  return fmt::format("{} | {} | {} | {}", j.value("estimator", "?"), j.value("force", "?"), j.value("dataset", "?"), j.value("wheel", "?"));
}
}  // namespace

// Whether a pooled timing row has the thread CPU clock's figures, each
// repetition with its reference pass (schema 3.4).
bool HasCpuTiming(const J& row) {
  if (!row.contains("by_repetition") || !row["by_repetition"].is_object()) return false;
  const J& r = row["by_repetition"];
  for (const char* k : {"per_sample_cpu_ns", "solve_p99_cpu_ns", "reference_cpu_ns"})
    if (!r.contains(k) || !r[k].is_array()) return false;
  const std::size_t n = r["reference_cpu_ns"].size();
  if (r["per_sample_cpu_ns"].size() != n || r["solve_p99_cpu_ns"].size() != n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (!r["reference_cpu_ns"][i].is_number() || !r["per_sample_cpu_ns"][i].is_number() ||
        !(r["solve_p99_cpu_ns"][i].is_number() || r["solve_p99_cpu_ns"][i].is_null()))
      return false;
  return true;
}

// Timing, per estimator and force source: repetitions as ratios to the
// reference workload (CPU clock: the pass of the same repetition; wall clock:
// the run's).
struct TimingVerdicts {
  std::string error;                              ///< pools differ (a mismatch)
  int compared = 0, skipped = 0;
  std::string skipped_rows;
  std::map<std::string, std::string> regressions;  ///< "pool | metric" -> its table cells
  std::map<std::string, double> effect;            ///< "pool | metric" -> median ratio current / baseline
};

TimingVerdicts CompareTiming(const J& base, const J& cur, const GateTolerances& tol) {
  TimingVerdicts v;
  const double ref_b = base["reference_workload_ns"].get<double>(), ref_c = cur["reference_workload_ns"].get<double>();
  std::map<std::string, const J*> tb, tc;
  for (const auto& t : base["timing"]) tb[t.value("estimator", "?") + " | " + t.value("force", "?")] = &t;
  for (const auto& t : cur["timing"]) tc[t.value("estimator", "?") + " | " + t.value("force", "?")] = &t;
  for (const auto& [k, x] : tb)
    if (!tc.count(k)) {
      v.error = "timing pool missing in current: " + k;
      return v;
    }
  for (const auto& [k, y] : tc)
    if (!tb.count(k)) {
      v.error = "timing pool missing in baseline: " + k;
      return v;
    }
  for (const auto& [k, x] : tb) {
    const J& y = *tc[k];
    if (!x->value("comparable", true) || !y.value("comparable", true)) {
      ++v.skipped;
      v.skipped_rows += fmt::format("| {} | timing | | | | not compared (merged from shards timed on different hosts or repetitions) |\n", k);
      continue;
    }
    // The thread CPU clock where both runs have it (schema 3.4): each
    // repetition over the reference pass its jobs timed right after it; else
    // the wall clock over the run's reference workload.
    const bool cpu = HasCpuTiming(*x) && HasCpuTiming(y);
    auto ratios = [cpu](const J& t, const char* metric, double ref) {
      std::vector<double> r;
      const J& reps = t["by_repetition"];
      const J& values = reps[cpu ? fmt::format("{}_cpu_ns", metric) : fmt::format("{}_ns", metric)];
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!values[i].is_number()) continue;  // a repetition without a sampled solve
        const double divisor = cpu ? reps["reference_cpu_ns"][i].get<double>() : ref;
        if (divisor > 0) r.push_back(values[i].get<double>() / divisor);
      }
      return r;
    };
    for (const auto& [metric, threshold] : {std::pair<const char*, double>{"per_sample", tol.per_sample_ratio}, {"solve_p99", tol.solve_ratio}}) {
      const auto rb = ratios(*x, metric, ref_b), rc = ratios(y, metric, ref_c);
      if (rb.empty() && rc.empty()) continue;  // no solves on either side
      if (static_cast<int>(rb.size()) < tol.min_repetitions || static_cast<int>(rc.size()) < tol.min_repetitions) {
        ++v.skipped;
        v.skipped_rows += fmt::format("| {} | {} / reference ({}) | {} repetitions | {} repetitions | | not compared (fewer than {}) |\n", k,
                                      metric, cpu ? "CPU clock" : "wall clock", rb.size(), rc.size(), tol.min_repetitions);
        continue;
      }
      ++v.compared;
      const double mb = Quantile(rb, 0.5), mc = Quantile(rc, 0.5);
      const double effect = mb > 0 ? mc / mb : (mc > 0 ? INFINITY : 1.0);
      const double p = MannWhitneyGreaterP(rb, rc);
      const std::string key = fmt::format("{} | {} / reference ({})", k, metric, cpu ? "CPU clock" : "wall clock");
      v.effect[key] = effect;
      if (!(effect > threshold && p < tol.timing_alpha)) continue;  // timings vary: only regressions are shown
      v.regressions[key] = fmt::format("{:.4g} | {:.4g} | x{:.2f} > x{:.2f}, p = {:.3g}", mb, mc, effect, threshold, p);
    }
  }
  return v;
}

// Accuracy and honesty on evidence, per row (estimator, force source).
struct AccuracyVerdicts {
  std::string rows;
  int regressions = 0, changes = 0, rows_compared = 0;
  int rows_untestable = 0;  ///< too few jobs for the one-sided test to reach accuracy_alpha after the correction
  int jobs_needed = 0;      ///< the fewest jobs that can
};

// Whether the signed ranks of d (zeros dropped, mid-ranks for ties) sum
// higher on the positive side: the direction the Wilcoxon statistic leans.
bool RanksLeanPositive(const std::vector<double>& d_in) {
  std::vector<double> d;
  for (double x : d_in)
    if (std::isfinite(x) && std::abs(x) > 1e-9) d.push_back(x);
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  double pos = 0, neg = 0;
  for (std::size_t i = 0; i < d.size();) {
    std::size_t j = i;
    while (j + 1 < d.size() && std::abs(std::abs(d[j + 1]) - std::abs(d[i])) <= 1e-9) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) (d[k] > 0 ? pos : neg) += rank;
    i = j + 1;
  }
  return pos > neg;
}

AccuracyVerdicts CompareAccuracy(const std::map<std::string, const J*>& b, const std::map<std::string, const J*>& c, const GateTolerances& tol) {
  AccuracyVerdicts v;
  struct Metric {
    const char* key;
    bool higher_is_better;
    double threshold;
  };
  const Metric metrics[] = {{key::kScore, true, tol.score},
                            {key::kBoundAboveTruth, false, tol.bound_above_truth},
                            {key::kMae, false, tol.mae},
                            {key::kAvailability, true, tol.availability}};
  auto at = [](const J& j, const char* k) -> std::optional<double> {
    if (!j.contains(k) || !j[k].is_number()) return std::nullopt;
    return j[k].get<double>();
  };
  // Row -> the jobs' (baseline, current) pairs, in key order.
  std::map<std::string, std::vector<std::pair<const J*, const J*>>> by_row;
  for (const auto& [k, jb] : b) by_row[jb->value("estimator", "?") + " | " + jb->value("force", "?")].push_back({jb, c.at(k)});
  v.rows_compared = static_cast<int>(by_row.size());
  struct Test {
    std::string row;
    const Metric* m;
    double base_mean, cur_mean, worse_mean, p;
    std::size_t n;
  };
  std::vector<Test> tests;
  for (const auto& [row, pairs] : by_row)
    for (const Metric& m : metrics) {
      // d > 0: worse. An estimate that disappears is the worst MAE there is
      // (the friction range); one that appears, the best.
      std::vector<double> d;
      double sb = 0, sc = 0;
      std::size_t nb = 0, nc = 0;
      for (const auto& [x, y] : pairs) {
        const auto vb = at(*x, m.key), vc = at(*y, m.key);
        if (vb) sb += *vb, ++nb;
        if (vc) sc += *vc, ++nc;
        if (vb && vc) d.push_back(m.higher_is_better ? *vb - *vc : *vc - *vb);
        else if (vb && !vc && std::string(m.key) == key::kMae) d.push_back(kMuMax);
        else if (!vb && vc && std::string(m.key) == key::kMae) d.push_back(-kMuMax);
      }
      if (d.empty()) continue;
      double sum = 0;
      for (double x : d) sum += x;
      const double worse_mean = sum / static_cast<double>(d.size());
      // One-sided: half the two-sided p where the signed ranks lean the
      // worse way (the test's own direction, not the mean's), else 1.
      const double p2 = WilcoxonSignedRankP(d);
      tests.push_back({row, &m, nb ? sb / static_cast<double>(nb) : NAN, nc ? sc / static_cast<double>(nc) : NAN, worse_mean,
                       RanksLeanPositive(d) ? p2 / 2 : 1.0, d.size()});
    }
  std::vector<double> p;
  for (const auto& t : tests) p.push_back(t.p);
  const auto adj = HolmAdjust(p);
  // A row whose smallest possible one-sided p (2^-n) times the family's size
  // cannot go below alpha is never flagged on evidence: say so.
  const double family = std::max<double>(1.0, static_cast<double>(tests.size()));
  v.jobs_needed = static_cast<int>(std::ceil(std::log2(family / tol.accuracy_alpha) - 1e-12));
  for (const auto& [row, pairs] : by_row)
    v.rows_untestable += static_cast<int>(pairs.size()) < v.jobs_needed;
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const Test& t = tests[i];
    if (t.worse_mean == 0.0) continue;
    const bool worse = adj[i] < tol.accuracy_alpha && t.worse_mean > t.m->threshold;
    ++v.changes;
    v.regressions += worse;
    v.rows += fmt::format("| {} | {} | {:.4g} | {:.4g} | {:+.4g} ({}) | {:.3g}, {:.3g} | {} |\n", MdCell(t.row), t.m->key, t.base_mean, t.cur_mean,
                          t.m->higher_is_better ? -t.worse_mean : t.worse_mean, t.n, t.p, adj[i], worse ? "REGRESSION" : "ok");
  }
  // A job that breaks fails by itself.
  for (const auto& [k, jb] : b) {
    const J& x = *jb;
    const J& y = *c.at(k);
    const auto sb = at(x, key::kScore), sc = at(y, key::kScore), mb = at(x, key::kMae), mc = at(y, key::kMae);
    std::string why;
    if (sb && (!sc || *sc < *sb - tol.gross_score)) why = fmt::format("score {:.4g} -> {}", *sb, sc ? fmt::format("{:.4g}", *sc) : "-");
    else if (mb && !mc) why = fmt::format("mae {:.4g} -> - (the estimate disappeared)", *mb);
    else if (mb && mc && *mc > *mb + tol.gross_mae) why = fmt::format("mae {:.4g} -> {:.4g}", *mb, *mc);
    if (why.empty()) continue;
    ++v.regressions;
    v.rows += fmt::format("| {} | {} | | | | | REGRESSION (one job broke) |\n", MdCell(k), why);
  }
  return v;
}

GateResult Gate(const J& base, const J& cur, const GateTolerances& tol, const std::vector<J>& reruns) {
  GateResult g;
  auto mismatch = [&](const std::string& why) {
    g.exit_code = 2;
    g.table = why + "\n";
    return g;
  };
  if (VersionMajor(base.value("schema", "")) != VersionMajor(kResultsSchema) ||
      VersionMajor(cur.value("schema", "")) != VersionMajor(kResultsSchema))
    return mismatch(fmt::format("not both {} files (major {})", kResultsSchema, VersionMajor(kResultsSchema)));
  const std::string vb = base.value("score_version", ""), vc = cur.value("score_version", "");
  if (VersionMajor(vb).empty() || VersionMajor(vb) != VersionMajor(vc))
    return mismatch(fmt::format("score versions differ: baseline '{}', current '{}'; scores of different majors mean different things "
                                "(regenerate the baseline with --update-baseline)", vb, vc));
  auto prov = [](const J& r, const char* k, const char* dflt) {
    return r.contains("provenance") && r["provenance"].is_object() && r["provenance"].contains(k) && r["provenance"][k].is_string()
               ? r["provenance"][k].get<std::string>()
               : std::string(dflt);
  };
  if (prov(base, "split", "dev") != prov(cur, "split", "dev") || prov(base, "split_seed_hash", "") != prov(cur, "split_seed_hash", ""))
    return mismatch(fmt::format("splits differ: baseline '{}' ({}), current '{}' ({}); the gate compares runs of one split, the dev split in CI "
                                "(docs/metrics.md, \"Held-out split\")",
                                prov(base, "split", "dev"), prov(base, "split_seed_hash", "no seed"), prov(cur, "split", "dev"),
                                prov(cur, "split_seed_hash", "no seed")));
  if (base["suite"] != cur["suite"])
    return mismatch(fmt::format("suites differ: baseline '{}', current '{}'", base["suite"].get<std::string>(), cur["suite"].get<std::string>()));
  std::map<std::string, const J*> b, c;
  for (const auto& j : base["jobs"]) b[Key(j)] = &j;
  for (const auto& j : cur["jobs"]) c[Key(j)] = &j;
  std::string missing;
  for (const auto& [k, j] : b)
    if (!c.count(k)) missing += (missing.empty() ? "" : "; ") + std::string("missing in current: ") + k;
  for (const auto& [k, j] : c)
    if (!b.count(k)) missing += (missing.empty() ? "" : "; ") + std::string("missing in baseline: ") + k;
  if (!missing.empty()) return mismatch("the runs do not have the same jobs: " + missing);
  const double ref_b = base["reference_workload_ns"].get<double>(), ref_c = cur["reference_workload_ns"].get<double>();
  const AccuracyVerdicts av = CompareAccuracy(b, c, tol);
  const std::string& rows = av.rows;
  int regressions = av.regressions;
  const int changes = av.changes;
  // Timing: a slowdown counts only when every rerun shows it too, so one
  // disturbed run (a busy neighbour on a shared machine) does not fail the gate.
  const TimingVerdicts tv = CompareTiming(base, cur, tol);
  if (!tv.error.empty()) return mismatch(tv.error);
  std::vector<TimingVerdicts> rerun_verdicts;
  for (std::size_t i = 0; i < reruns.size(); ++i) {
    const J& r = reruns[i];
    if (r.value("schema", "") != cur.value("schema", "") || r.value("score_version", "") != cur.value("score_version", "") ||
        r["suite"] != cur["suite"])
      return mismatch(fmt::format("rerun {} is not a run of the same suite with the same schema and score version as the current run", i + 1));
    std::map<std::string, int> keys;
    for (const auto& j : r["jobs"]) ++keys[Key(j)];
    bool same = keys.size() == c.size();
    for (const auto& [k, n] : keys) same = same && c.count(k) && n == 1;
    if (!same) return mismatch(fmt::format("rerun {} does not have the current run's jobs", i + 1));
    rerun_verdicts.push_back(CompareTiming(base, r, tol));
    if (!rerun_verdicts.back().error.empty()) return mismatch(fmt::format("rerun {}: {}", i + 1, rerun_verdicts.back().error));
  }
  std::string timing_rows = tv.skipped_rows;
  int timing_regressions = 0, not_reproduced = 0;
  for (const auto& [key, cells] : tv.regressions) {
    std::string in_reruns;
    bool everywhere = true;
    for (std::size_t i = 0; i < rerun_verdicts.size(); ++i) {
      const bool there = rerun_verdicts[i].regressions.count(key) > 0;
      everywhere = everywhere && there;
      const auto e = rerun_verdicts[i].effect.find(key);
      in_reruns += fmt::format("{}rerun {}: x{:.2f}{}", i ? ", " : "", i + 1, e == rerun_verdicts[i].effect.end() ? NAN : e->second,
                               there ? "" : " (not significant)");
    }
    if (everywhere) ++timing_regressions;
    else ++not_reproduced;
    timing_rows += fmt::format("| {} | {} | {}{} |\n", key, cells, everywhere ? "REGRESSION" : "not reproduced, not counted",
                               in_reruns.empty() ? "" : " (" + in_reruns + ")");
  }
  const int timing_compared = tv.compared, timing_skipped = tv.skipped;
  regressions += timing_regressions;
  g.table = fmt::format("| row or job (estimator, forces[, dataset, wheel]) | metric | baseline | current | change (n jobs) | one-sided p, Holm | verdict |\n"
                        "|---|---|---|---|---|---|---|\n{}", rows);
  if (av.rows_untestable)
    g.table += fmt::format("\n{} of {} rows have too few jobs for the paired test to reach p < {} after the correction (at least {} are "
                           "needed): only the gross rules for single jobs apply to them\n",
                           av.rows_untestable, av.rows_compared, tol.accuracy_alpha, av.jobs_needed);
  g.table += fmt::format("\n{} jobs compared in {} rows, {} row metrics changed, {} regressions (a row's change counts when its Holm-corrected "
                         "p < {} and its mean moves past the threshold: score -{}, bound_above_truth +{}, mae +{}, availability -{}; a job by "
                         "itself when its score drops by more than {}, its MAE rises by more than {} or its estimate disappears) (reference "
                         "workload, wall clock: baseline {:.0f} ns, current {:.0f} ns; CPU clock: baseline {:.0f} ns, current {:.0f} ns)\n",
                         b.size(), av.rows_compared, changes, regressions - timing_regressions, tol.accuracy_alpha, tol.score, tol.bound_above_truth,
                         tol.mae, tol.availability, tol.gross_score, tol.gross_mae, ref_b, ref_c, base.value("reference_workload_cpu_ns", 0.0),
                         cur.value("reference_workload_cpu_ns", 0.0));
  if (!timing_rows.empty())
    g.table += fmt::format("\n| pool (estimator, forces) | timing | baseline (median) | current (median) | effect | verdict |\n|---|---|---|---|---|---|\n{}",
                           timing_rows);
  g.table += fmt::format("\ntiming: {} comparisons, {} regressions, {} not reproduced in {} rerun(s), {} not compared (slowdown counts above x{} "
                         "per sample or x{} solve p99 with one-sided Mann-Whitney p < {}, in the run and every rerun; thread CPU clock where both runs have it)\n",
                         timing_compared, timing_regressions, not_reproduced, reruns.size(), timing_skipped, tol.per_sample_ratio,
                         tol.solve_ratio, tol.timing_alpha);
  g.exit_code = regressions ? 1 : 0;
  return g;
}

}  // namespace mubench
