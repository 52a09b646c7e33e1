#include "benchmarks/harness/gate.h"

#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "benchmarks/harness/mann_whitney.h"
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
  std::string rows;
  int regressions = 0, changes = 0;
  auto row = [&](const std::string& key, const char* metric, const J& vb, const J& vc, bool worse) {
    const std::string sb = vb.is_null() ? "-" : fmt::format("{:.4g}", vb.get<double>());
    const std::string sc = vc.is_null() ? "-" : fmt::format("{:.4g}", vc.get<double>());
    if (!worse && sb == sc) return;
    ++changes;
    regressions += worse;
    rows += fmt::format("| {} | {} | {} | {} | {} |\n", key, metric, sb, sc, worse ? "REGRESSION" : "ok");
  };
  for (const auto& [k, jb] : b) {
    const J& x = *jb;
    const J& y = *c[k];
    auto num = [](const J& v, double dflt) { return v.is_null() ? dflt : v.get<double>(); };
    auto at = [](const J& j, const char* k) { return j.contains(k) ? j[k] : J(); };
    // An estimate that disappears counts as infinitely worse accuracy.
    row(k, key::kMae, at(x, key::kMae), at(y, key::kMae),
        !at(x, key::kMae).is_null() && (at(y, key::kMae).is_null() || num(y[key::kMae], 0) > num(x[key::kMae], 0) + tol.mae));
    row(k, key::kBoundAboveTruth, at(x, key::kBoundAboveTruth), at(y, key::kBoundAboveTruth),
        num(at(y, key::kBoundAboveTruth), 0) > num(at(x, key::kBoundAboveTruth), 0) + tol.bound_above_truth);
    row(k, key::kAvailability, at(x, key::kAvailability), at(y, key::kAvailability),
        num(at(y, key::kAvailability), 0) < num(at(x, key::kAvailability), 0) - tol.availability);
    row(k, key::kScore, at(x, key::kScore), at(y, key::kScore), num(at(y, key::kScore), 0) < num(at(x, key::kScore), 0) - tol.score);
  }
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
  g.table = fmt::format("| job (estimator, forces, dataset, wheel) | metric | baseline | current | verdict |\n|---|---|---|---|---|\n{}", rows);
  g.table += fmt::format("\n{} jobs compared, {} values changed, {} regressions (reference workload, wall clock: baseline {:.0f} ns, current {:.0f} ns; "
                         "CPU clock: baseline {:.0f} ns, current {:.0f} ns)\n",
                         b.size(), changes, regressions - timing_regressions, ref_b, ref_c, base.value("reference_workload_cpu_ns", 0.0),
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
