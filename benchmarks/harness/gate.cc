#include "benchmarks/harness/gate.h"

#include <cmath>
#include <map>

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

GateResult Gate(const J& base, const J& cur, const GateTolerances& tol) {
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
    // An estimate that disappears counts as infinitely worse accuracy.
    row(k, "mae", x["mae"], y["mae"], !x["mae"].is_null() && (y["mae"].is_null() || num(y["mae"], 0) > num(x["mae"], 0) + tol.mae));
    row(k, "overconfident", x["overconfident"], y["overconfident"], num(y["overconfident"], 0) > num(x["overconfident"], 0) + tol.overconfident);
    row(k, "availability", x["availability"], y["availability"], num(y["availability"], 0) < num(x["availability"], 0) - tol.availability);
    row(k, "correct_abstention", x["correct_abstention"], y["correct_abstention"],
        num(y["correct_abstention"], 1) < num(x["correct_abstention"], 1) - tol.correct_abstention);
    row(k, "score", x["score"], y["score"], num(y["score"], 0) < num(x["score"], 0) - tol.score);
  }
  // Timing, per estimator and force source: repetitions as ratios to the reference workload.
  std::map<std::string, const J*> tb, tc;
  for (const auto& t : base["timing"]) tb[t.value("estimator", "?") + " | " + t.value("force", "?")] = &t;
  for (const auto& t : cur["timing"]) tc[t.value("estimator", "?") + " | " + t.value("force", "?")] = &t;
  std::string timing_rows;
  int timing_compared = 0, timing_skipped = 0, timing_regressions = 0;
  for (const auto& [k, x] : tb)
    if (!tc.count(k)) return mismatch("timing pool missing in current: " + k);
  for (const auto& [k, y] : tc)
    if (!tb.count(k)) return mismatch("timing pool missing in baseline: " + k);
  for (const auto& [k, x] : tb) {
    const J& y = *tc[k];
    if (!x->value("comparable", true) || !y.value("comparable", true)) {
      ++timing_skipped;
      timing_rows += fmt::format("| {} | timing | | | not compared (merged from shards timed on different hosts or repetitions) |\n", k);
      continue;
    }
    auto ratios = [](const J& t, const char* metric, double ref) {
      std::vector<double> v;
      for (const auto& e : t["by_repetition"][metric]) v.push_back(e.get<double>() / ref);
      return v;
    };
    for (const auto& [metric, threshold] : {std::pair<const char*, double>{"per_sample_ns", tol.per_sample_ratio}, {"solve_p99_ns", tol.solve_ratio}}) {
      const auto rb = ratios(*x, metric, ref_b), rc = ratios(y, metric, ref_c);
      if (rb.empty() && rc.empty()) continue;  // no solves on either side
      if (static_cast<int>(rb.size()) < tol.min_repetitions || static_cast<int>(rc.size()) < tol.min_repetitions) {
        ++timing_skipped;
        timing_rows += fmt::format("| {} | {} / reference | {} repetitions | {} repetitions | not compared (fewer than {}) |\n", k, metric,
                                   rb.size(), rc.size(), tol.min_repetitions);
        continue;
      }
      ++timing_compared;
      const double mb = Quantile(rb, 0.5), mc = Quantile(rc, 0.5);
      const double effect = mb > 0 ? mc / mb : (mc > 0 ? INFINITY : 1.0);
      const double p = MannWhitneyGreaterP(rb, rc);
      const bool worse = effect > threshold && p < tol.timing_alpha;
      if (!worse) continue;  // timings vary: only regressions are shown
      ++timing_regressions;
      timing_rows += fmt::format("| {} | {} / reference | {:.4g} | {:.4g} | REGRESSION (x{:.2f} > x{:.2f}, p = {:.3g}) |\n", k, metric, mb, mc,
                                 effect, threshold, p);
    }
  }
  regressions += timing_regressions;
  g.table = fmt::format("| job (estimator, forces, dataset, wheel) | metric | baseline | current | verdict |\n|---|---|---|---|---|\n{}", rows);
  g.table += fmt::format("\n{} jobs compared, {} values changed, {} regressions (reference workload: baseline {:.0f} ns, current {:.0f} ns)\n",
                         b.size(), changes, regressions - timing_regressions, ref_b, ref_c);
  if (!timing_rows.empty())
    g.table += fmt::format("\n| pool (estimator, forces) | timing | baseline (median) | current (median) | verdict |\n|---|---|---|---|---|\n{}", timing_rows);
  g.table += fmt::format("\ntiming: {} comparisons, {} regressions, {} not compared (slowdown counts above x{} per sample or x{} solve p99 "
                         "with one-sided Mann-Whitney p < {})\n",
                         timing_compared, timing_regressions, timing_skipped, tol.per_sample_ratio, tol.solve_ratio, tol.timing_alpha);
  g.exit_code = regressions ? 1 : 0;
  return g;
}

}  // namespace mubench
