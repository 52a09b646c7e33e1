#include "benchmarks/harness/dashboard.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "benchmarks/harness/history.h"
#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/report.h"
#include "core/text_escape.h"

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

const char* const kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string Str(const J& j, const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string(); }

// A JSON list of labels as an attribute value (the filter script parses it).
std::string ListAttr(const std::set<std::string>& values) {
  J a = J::array();
  for (const auto& v : values) a.push_back(v);
  return Xml(a.dump());
}

// A numeric cell: the shown text and the value the sort uses (empty: none).
std::string NumCell(const J& v, const char* spec = "{:.3f}") {
  if (!v.is_number()) return "<td data-v=''>-</td>";
  const double x = v.get<double>();
  return fmt::format("<td data-v='{}'>{}</td>", x, fmt::format(fmt::runtime(spec), x));
}
std::string NumCell(double x, bool has, const char* spec = "{:.3f}") { return has ? NumCell(J(x), spec) : NumCell(J(), spec); }

std::string TextCell(const std::string& s) { return fmt::format("<td>{}</td>", Xml(s)); }

std::string Head(const std::vector<const char*>& cols) {
  std::string h = "<thead><tr>";
  for (const char* c : cols) h += fmt::format("<th scope='col'>{}</th>", c);
  return h + "</tr></thead>\n";
}

// The plot inside the page: scalable (a viewBox) and labelled.
std::string InlineSvg(std::string svg, const std::string& label) {
  const auto w = svg.find("width='"), h = svg.find("height='");
  if (w != std::string::npos && h != std::string::npos) {
    const std::string width = svg.substr(w + 7, svg.find('\'', w + 7) - (w + 7)), height = svg.substr(h + 8, svg.find('\'', h + 8) - (h + 8));
    svg.insert(4, fmt::format(" viewBox='0 0 {} {}' role='img' aria-label='{}' class='plot'", width, height, Xml(label)));
  }
  return svg;
}

// Score over runs (oldest first) per force source of one estimator.
std::string TrendSvg(const std::string& estimator, const std::vector<HistoryRun>& runs,
                     const std::map<std::string, std::map<std::int64_t, double>>& by_force) {
  const double W = 900, H = 300, L = 50, R = 150, T = 30, B = 60;
  const std::size_t n = runs.size();
  auto X = [&](std::size_t i) { return n <= 1 ? L + (W - L - R) / 2 : L + (W - L - R) * static_cast<double>(i) / static_cast<double>(n - 1); };
  auto Y = [&](double v) { return T + (H - T - B) * (1 - std::clamp(v, 0.0, 100.0) / 100.0); };
  std::string s = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' viewBox='0 0 {0} {1}' width='{0}' height='{1}' class='plot' role='img' aria-label='{2}' "
      "font-family='sans-serif' font-size='12'>\n",
      W, H, Xml(estimator + ": score over commits"));
  s += fmt::format("<text x='{}' y='18'>{}: score over commits (mean over datasets and wheels)</text>\n", L, Xml(estimator));
  s += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#888'/>\n", L, T, W - L - R, H - T - B);
  for (int v = 0; v <= 100; v += 20)
    s += fmt::format("<text x='{}' y='{}' text-anchor='end'>{}</text><line x1='{}' x2='{}' y1='{}' y2='{}' stroke='#eee'/>\n", L - 5, Y(v) + 4, v, L,
                     W - R, Y(v), Y(v));
  const std::size_t every = std::max<std::size_t>(1, n / 10);
  for (std::size_t i = 0; i < n; i += every)
    s += fmt::format("<text x='{:.1f}' y='{}' text-anchor='end' transform='rotate(-30 {:.1f} {})'>{}</text>\n", X(i), H - B + 16, X(i), H - B + 16,
                     Xml(runs[i].commit.substr(0, 8)));
  std::size_t k = 0;
  for (const auto& [force, values] : by_force) {
    const char* c = kColors[k % 10];
    std::string d, dots;
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = values.find(runs[i].id);
      if (it == values.end()) continue;
      d += fmt::format("{}{:.1f},{:.1f} ", d.empty() ? "M" : "L", X(i), Y(it->second));
      dots += fmt::format("<circle cx='{:.1f}' cy='{:.1f}' r='3' fill='{}'><title>{} {}: {:.2f}</title></circle>", X(i), Y(it->second), c,
                          Xml(runs[i].commit), Xml(force), it->second);
    }
    if (!d.empty()) s += fmt::format("<path d='{}' fill='none' stroke='{}' stroke-width='1.5'/>{}\n", d, c, dots);
    s += fmt::format("<text x='{}' y='{}' fill='{}'>{}</text>\n", W - R + 10, T + 10 + 15 * k, c, Xml(force));
    ++k;
  }
  return s + "</svg>\n";
}

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
td:nth-child(-n+4), th:nth-child(-n+4) { text-align: left; }
th { background: #f0f0f0; cursor: pointer; position: sticky; top: 0; }
th[aria-sort=ascending]::after { content: " \25B2"; }
th[aria-sort=descending]::after { content: " \25BC"; }
tbody tr:nth-child(even) { background: #fafafa; }
.filters { background: #f7f7f7; border: 1px solid #ddd; padding: 0.5em 1em; margin: 1em 0; }
.filters label { margin-right: 1.5em; }
.plots { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; width: 600px; max-width: 100%; }
figure svg.plot { width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 12px; }
.prov { font-size: 12px; color: #555; }
.hidden { display: none; }
)css";

// Sorting by a header click and filtering by the selects; without JavaScript
// every table is complete and in score order.
constexpr const char* kScript = R"js(
(function () {
  function key(td) {
    var v = td.getAttribute('data-v');
    if (v === null) return { n: false, s: td.textContent.toLowerCase() };
    return v === '' ? { n: true, x: null } : { n: true, x: parseFloat(v) };
  }
  document.querySelectorAll('table.sortable').forEach(function (table) {
    table.querySelectorAll('thead th').forEach(function (th, col) {
      th.tabIndex = 0;
      function sort() {
        var asc = th.getAttribute('aria-sort') !== 'ascending';
        table.querySelectorAll('thead th').forEach(function (o) { o.removeAttribute('aria-sort'); });
        th.setAttribute('aria-sort', asc ? 'ascending' : 'descending');
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var ka = key(a.cells[col]), kb = key(b.cells[col]);
          if (ka.n) {
            if (ka.x === null) return kb.x === null ? 0 : 1;  // no value: last either way
            if (kb.x === null) return -1;
            return asc ? ka.x - kb.x : kb.x - ka.x;
          }
          return asc ? ka.s.localeCompare(kb.s) : kb.s.localeCompare(ka.s);
        });
        rows.forEach(function (r) { body.appendChild(r); });
      }
      th.addEventListener('click', sort);
      th.addEventListener('keydown', function (e) { if (e.key === 'Enter') sort(); });
    });
  });
  var selects = document.querySelectorAll('select[data-filter]');
  function apply() {
    var want = {};
    selects.forEach(function (s) { want[s.getAttribute('data-filter')] = s.value; });
    var shown = 0, total = 0;
    document.querySelectorAll('[data-roads]').forEach(function (el) {
      var ok = true;
      Object.keys(want).forEach(function (k) {
        if (want[k] === '') return;
        var list = JSON.parse(el.getAttribute('data-' + k) || '[]');
        if (list.indexOf(want[k]) < 0) ok = false;
      });
      el.classList.toggle('hidden', !ok);
      if (el.closest('#leaderboard')) { total++; if (ok) shown++; }
    });
    var out = document.getElementById('shown');
    if (out) out.textContent = shown + ' of ' + total + ' jobs shown';
  }
  // index.html?forces=ukf&roads=ice preselects filters (a link to a view).
  var params = new URLSearchParams(location.search);
  selects.forEach(function (s) {
    var v = params.get(s.getAttribute('data-filter'));
    if (v !== null) s.value = v;
    s.addEventListener('change', apply);
  });
  document.getElementById('filters').classList.remove('hidden');
  apply();
})();
)js";

}  // namespace

Dashboard BuildDashboard(const J& results, const HistoryDb* db, const std::vector<std::string>& topo, std::size_t inline_cap) {
  Dashboard d;
  const J& jobs = results["jobs"];
  const std::string suite = Str(results, "suite");
  const J& prov = results.contains("provenance") ? results["provenance"] : J::object();
  std::set<std::string> all_roads, all_forces, all_wheels;
  auto roads_of = [](const J& j) {
    std::set<std::string> r;
    if (j.contains("segments") && j["segments"].is_array())
      for (const auto& s : j["segments"])
        if (s.is_object() && s.contains("road") && s["road"].is_string()) r.insert(s["road"].get<std::string>());
    return r;
  };
  for (const auto& j : jobs) {
    for (const auto& r : roads_of(j)) all_roads.insert(r);
    all_forces.insert(Str(j, "force"));
    all_wheels.insert(Str(j, "wheel"));
  }
  // Jobs in score order (no score last), then in job order.
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto score = [&](std::size_t i) { return jobs[i].contains("score") && jobs[i]["score"].is_number() ? jobs[i]["score"].get<double>() : -1e300; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score(a) > score(b); });

  std::string h = "<!DOCTYPE html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n";
  h += "<meta name='viewport' content='width=device-width, initial-scale=1'>\n";
  h += fmt::format("<title>mubench: suite {}</title>\n<style>{}</style>\n</head>\n<body>\n", Xml(suite), kStyle);
  h += fmt::format("<h1>mubench: suite <code>{}</code></h1>\n<p>{}</p>\n", Xml(suite), Xml(Str(results, "suite_description")));
  h += fmt::format("<p class='prov'>commit <code>{}</code> ({}), run {} on {}, {} build; {}, score version {} (docs/metrics.md); {} jobs</p>\n",
                   Xml(Str(prov, "git_commit")), Xml(Str(prov, "git_commit_date").empty() ? "commit date unknown" : Str(prov, "git_commit_date")),
                   Xml(Str(prov, "date")), Xml(Str(prov, "host")), Xml(Str(prov, "build_type")), Xml(Str(results, "schema")),
                   Xml(Str(results, "score_version")), jobs.size());
  // Filters: hidden until the script runs (without it they would do nothing).
  h += "<form id='filters' class='filters hidden' onsubmit='return false'>Filter: ";
  auto select = [&](const char* key, const char* label, const std::set<std::string>& values) {
    std::string s = fmt::format("<label>{} <select id='filter-{}' data-filter='{}'><option value=''>all</option>", label, key, key);
    for (const auto& v : values) s += fmt::format("<option value='{0}'>{0}</option>", Xml(v));
    return s + "</select></label>";
  };
  h += select("roads", "road", all_roads) + select("forces", "force source", all_forces) + select("wheels", "wheel", all_wheels);
  h += "<span id='shown'></span></form>\n";

  // Ranking: the leaderboard's rows and ranks (ranking.h), table by table.
  {
    std::map<std::pair<std::string, std::string>, std::pair<std::set<std::string>, std::set<std::string>>> where;  // roads, wheels
    for (const auto& j : jobs) {
      auto& w = where[{Str(j, "estimator"), Str(j, "force")}];
      for (const auto& x : roads_of(j)) w.first.insert(x);
      w.second.insert(Str(j, "wheel"));
    }
    const std::vector<RankRow> rows = Rank(results);
    for (const ForceTable table : kForceTables) {
      bool any = false;
      for (const auto& r : rows) any = any || r.table == table;
      if (!any) continue;
      h += fmt::format("<h2>Ranking: {} (mean over datasets and wheels)</h2>\n<table class='sortable ranking'>\n", Xml(ForceTableTitle(table)));
      h += Head({"rank", "group", "estimator", "forces", "n", "score", "95 % CI", "interval score", "MAE", "90 % coverage", "lower end above truth",
                 "pinball (lower)", "road class RPS", "availability"});
      h += "<tbody>\n";
      for (const auto& r : rows) {
        if (r.table != table) continue;
        auto m = [](const RowMean& x, const char* spec) { return NumCell(x.value().value_or(0), x.value().has_value(), spec); };
        const auto& w = where[{r.estimator, r.force}];
        const std::string ci = std::isfinite(r.score_ci95.first) ? fmt::format("{:.1f} - {:.1f}", r.score_ci95.first, r.score_ci95.second) : "-";
        h += fmt::format("<tr data-roads='{}' data-forces='{}' data-wheels='{}'><td data-v='{}'>{}</td>{}{}{}<td data-v='{}'>{}</td>{}{}{}{}{}{}{}{}{}</tr>\n",
                         ListAttr(w.first), ListAttr({r.force}), ListAttr(w.second), r.rank, r.rank, TextCell(r.rank_group), TextCell(r.estimator),
                         TextCell(r.force), r.n_jobs, r.n_jobs, m(r.score, "{:.1f}"), TextCell(ci), m(r.interval_score, "{:.3f}"), m(r.mae, "{:.3f}"),
                         NumCell(r.coverage().value_or(0), r.coverage().has_value(), "{:.2f}"), m(r.bound_above_truth, "{:.3f}"),
                         m(r.pinball_lower, "{:.4f}"), m(r.road_class_rps, "{:.3f}"), m(r.availability, "{:.2f}"));
      }
      h += "</tbody></table>\n";
    }
  }

  // Leaderboard: every job, one row each.
  h += "<h2>Leaderboard: every job</h2>\n<p>Click a header to sort. Metrics: docs/metrics.md.</p>\n<table id='leaderboard' class='sortable'>\n";
  h += Head({"estimator", "forces", "dataset", "wheel", "roads", "score", "interval score", "MAE", "failed", "lower end above truth",
             "90 % coverage", "interval width", "road class RPS", "per sample (ns)", "plot"});
  h += "<tbody>\n";
  for (std::size_t i : order) {
    const J& j = jobs[i];
    const auto roads = roads_of(j);
    std::string road_text;
    for (const auto& r : roads) road_text += (road_text.empty() ? "" : ", ") + r;
    h += fmt::format("<tr id='job-{}' data-roads='{}' data-forces='{}' data-wheels='{}'>", i, ListAttr(roads), ListAttr({Str(j, "force")}),
                     ListAttr({Str(j, "wheel")}));
    h += TextCell(Str(j, "estimator")) + TextCell(Str(j, "force")) + TextCell(Str(j, "dataset")) + TextCell(Str(j, "wheel")) + TextCell(road_text);
    h += NumCell(j.value(key::kScore, J()), "{:.1f}") + NumCell(j.value(key::kIntervalScore, J())) + NumCell(j.value(key::kMae, J())) +
         NumCell(j.value(key::kFailed, J()), "{:.2f}") + NumCell(j.value(key::kBoundAboveTruth, J())) + NumCell(j.value(key::kCoverage, J()), "{:.2f}") +
         NumCell(j.value(key::kIntervalWidth, J())) + NumCell(j.value(key::kRoadClassRps, J())) + NumCell(j.value("per_sample_ns", J()), "{:.0f}");
    h += fmt::format("<td data-v='{0}'><a href='#plot-{0}'>plot</a></td></tr>\n", i);
  }
  h += "</tbody></table>\n";
  d.rows = jobs.size();

  // Per road segment.
  h += "<h2>Per road segment</h2>\n<table id='segments' class='sortable'>\n";
  h += Head({"estimator", "forces", "dataset", "wheel", "road", "true mu", "score", "mean estimate (second half)", "|error|", "availability",
             "lower end above truth", "force error (N)"});
  h += "<tbody>\n";
  for (std::size_t i : order) {
    const J& j = jobs[i];
    if (!j.contains("segments") || !j["segments"].is_array()) continue;
    for (const auto& s : j["segments"]) {
      if (!s.is_object()) continue;
      const std::string road = Str(s, "road");
      h += fmt::format("<tr data-roads='{}' data-forces='{}' data-wheels='{}'>", ListAttr({road}), ListAttr({Str(j, "force")}), ListAttr({Str(j, "wheel")}));
      h += TextCell(Str(j, "estimator")) + TextCell(Str(j, "force")) + TextCell(Str(j, "dataset")) + TextCell(Str(j, "wheel")) + TextCell(road);
      h += NumCell(s.value("true_mu", J()), "{:.2f}") + NumCell(s.value("score", J()), "{:.1f}") + NumCell(s.value("mean_second_half", J())) +
           NumCell(s.value("abs_error", J())) + NumCell(s.value(key::kAvailability, J()), "{:.2f}") + NumCell(s.value(key::kBoundAboveTruth, J())) +
           NumCell(s.value("force_error_n", J()), "{:.0f}") + "</tr>\n";
    }
  }
  h += "</tbody></table>\n";

  // Jobs that did not run: their estimator needs a signal this tire and source lack.
  if (results.contains("not_run") && results["not_run"].is_array() && !results["not_run"].empty()) {
    h += fmt::format("<h2>Not run ({} jobs)</h2>\n<p>These estimators need a signal that these tires and sources do not have, so their rows "
                     "are absent, not zero.</p>\n<table id='not-run' class='sortable'>\n",
                     results["not_run"].size());
    h += Head({"estimator", "forces", "dataset", "wheel", "why"});
    h += "<tbody>\n";
    for (const auto& j : results["not_run"]) {
      if (!j.is_object()) continue;
      h += fmt::format("<tr data-forces='{}' data-wheels='{}'>", ListAttr({Str(j, "force")}), ListAttr({Str(j, "wheel")}));
      h += TextCell(Str(j, "estimator")) + TextCell(Str(j, "force")) + TextCell(Str(j, "dataset")) + TextCell(Str(j, "wheel")) +
           TextCell(Str(j, "not_run")) + "</tr>\n";
    }
    h += "</tbody></table>\n";
  }

  // Plots, one per job, in job order: inline up to the cap, files beyond.
  h += fmt::format("<h2>mu estimate vs time, per job</h2>\n<p>The first {} plots are in the page; the others are files in plots/, linked.</p>\n"
                   "<div class='plots'>\n",
                   inline_cap);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const J& j = jobs[i];
    const std::string label = fmt::format("{} on {}, {}, wheel {}", Str(j, "estimator"), Str(j, "force"), Str(j, "dataset"), Str(j, "wheel"));
    h += fmt::format("<figure id='plot-{}' data-roads='{}' data-forces='{}' data-wheels='{}'>", i, ListAttr(roads_of(j)), ListAttr({Str(j, "force")}),
                     ListAttr({Str(j, "wheel")}));
    const JobSeries series = SeriesFromJson(j.contains("series") ? j["series"] : J());
    if (series.empty()) {
      h += fmt::format("<p>no series in results.json for this job{}</p><figcaption>{}</figcaption></figure>\n",
                       NumberAt(j, "instance").value_or(0) > 0 ? " (an instance k > 0: scored, not plotted)" : "", Xml(label));
      continue;
    }
    const std::string svg = MuPlotSvg({&j}, {series});
    if (d.inline_plots < inline_cap) {
      h += InlineSvg(svg, label);
      ++d.inline_plots;
    } else {
      // The job's number keeps the name unique; a long label is cut (a file name has 255 bytes).
      std::string leaf = SafeFileName(fmt::format("job-{:05}-{}-{}-{}-{}.svg", i, Str(j, "estimator"), Str(j, "force"), Str(j, "dataset"), Str(j, "wheel")));
      if (leaf.size() > 200) leaf = leaf.substr(0, 196) + ".svg";
      const std::string file = fmt::format("plots/{}", leaf);
      d.files.emplace_back(file, svg);
      h += fmt::format("<p><a href='{}'>plot (SVG file)</a></p>", Xml(file));
      ++d.linked_plots;
    }
    h += fmt::format("<figcaption>{}</figcaption></figure>\n", Xml(label));
  }
  h += "</div>\n";

  // Trends over commits from the history.
  h += "<h2>Trends over commits</h2>\n";
  if (!db) {
    h += "<p>No history given (mubench report --html DIR --results RUN_DIR --db FILE adds each estimator's score over commits).</p>\n";
  } else {
    const auto runs = OrderRuns(db->Runs(suite), topo);
    const auto means = db->Means("score", "", suite);
    std::map<std::string, std::map<std::string, std::map<std::int64_t, double>>> by_est;  // estimator -> force -> run -> mean
    for (const auto& m : means) by_est[m.estimator][m.force][m.run_id] = m.mean;
    std::set<std::string> estimators;
    for (const auto& j : jobs) estimators.insert(Str(j, "estimator"));
    h += fmt::format("<p>{} runs of suite <code>{}</code> in the history, oldest first.</p>\n<div class='plots'>\n", runs.size(), Xml(suite));
    for (const auto& est : estimators) {
      const auto it = by_est.find(est);
      if (it == by_est.end()) continue;
      std::set<std::string> forces;
      for (const auto& [f, v] : it->second) forces.insert(f);
      h += fmt::format("<figure data-roads='{}' data-forces='{}' data-wheels='{}'>{}<figcaption>{}</figcaption></figure>\n", ListAttr(all_roads),
                       ListAttr(forces), ListAttr(all_wheels), TrendSvg(est, runs, it->second), Xml(est));
      ++d.trend_charts;
    }
    h += "</div>\n";
    if (d.trend_charts == 0) h += "<p>The history has no runs of this suite's estimators.</p>\n";
  }
  h += fmt::format("<script>{}</script>\n</body>\n</html>\n", kScript);
  d.html = std::move(h);
  return d;
}

void WriteDashboard(const Dashboard& d, OutputFolder& out) {
  out.Write("index.html", d.html);
  for (const auto& [path, svg] : d.files) out.Write(path, svg);
  nlohmann::ordered_json marker;
  marker["written_by"] = "mubench";
  marker["kind"] = "dashboard";
  out.Commit(marker.dump() + "\n");
}

}  // namespace mubench
