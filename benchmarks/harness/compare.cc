#include "benchmarks/harness/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "benchmarks/harness/friedman.h"
#include "benchmarks/harness/rank_tests.h"
#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/results_schema.h"
#include "core/error.h"
#include "core/text_escape.h"

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

constexpr double kTie = 1e-6;  // score points: closer jobs are ties (solver round-off is below 1e-7)

std::string BlockKey(const J& j) {
  return EntryOf(j) + "\x1f" + fmt::format("{}", NumberAt(j, "instance").value_or(0)) + "\x1f" + StringAt(j, key::kWheel, "?");
}

}  // namespace

std::vector<ForceComparison> CompareRows(const J& results, const std::string& control) {
  // force -> estimator -> block -> score, forces and estimators in order of appearance.
  std::vector<std::string> forces;
  std::map<std::string, std::vector<std::string>> estimators;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> score;
  if (results.is_object() && results.contains(key::kJobs) && results[key::kJobs].is_array())
    for (const auto& j : results[key::kJobs]) {
      const std::string f = StringAt(j, key::kForce, ""), e = StringAt(j, key::kEstimator, "");
      if (f.empty() || e.empty()) continue;
      if (!score.count(f)) forces.push_back(f);
      auto& by_est = score[f];
      if (!by_est.count(e)) estimators[f].push_back(e);
      auto& blocks = by_est[e];
      const auto s = NumberAt(j, key::kScore);
      if (s && std::isfinite(*s)) blocks[BlockKey(j)] = *s;
    }
  if (!control.empty()) {
    bool found = false;
    for (const auto& f : forces)
      for (const auto& e : estimators[f]) found = found || e == control;
    if (!found) throw InputError(fmt::format("--control: no row is labelled '{}' in these results", control));
  }
  std::vector<ForceComparison> out;
  for (const auto& f : forces) {
    ForceComparison c;
    c.force = f;
    const auto& names = estimators[f];
    const auto& by_est = score[f];
    // The compared rows: those with the most scored jobs, on the jobs all of them ran.
    std::size_t most = 0;
    for (const auto& e : names) most = std::max(most, by_est.at(e).size());
    std::vector<std::string> compared, left;
    for (const auto& e : names) (by_est.at(e).size() == most && most > 0 ? compared : left).push_back(e);
    std::set<std::string> common;
    if (!compared.empty()) {
      for (const auto& [b, v] : by_est.at(compared[0])) common.insert(b);
      for (const auto& e : compared) {
        std::set<std::string> both;
        for (const auto& b : common)
          if (by_est.at(e).count(b)) both.insert(b);
        common = std::move(both);
      }
    }
    FriedmanResult fr;
    if (compared.size() >= 2 && common.size() >= 2) {
      std::vector<std::vector<double>> values;
      for (const auto& b : common) {
        std::vector<double> row;
        for (const auto& e : compared) row.push_back(by_est.at(e).at(b));
        values.push_back(std::move(row));
      }
      fr = Friedman(values, kTie);
    }
    // Order: compared rows by mean rank (by mean score without a test), then the rest by mean score.
    auto mean = [&](const std::string& e) {
      const auto& m = by_est.at(e);
      double s = 0;
      for (const auto& [b, v] : m) s += v;
      return m.empty() ? -INFINITY : s / static_cast<double>(m.size());
    };
    std::vector<std::size_t> order(compared.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (fr.k) return fr.mean_rank[a] < fr.mean_rank[b];
      return mean(compared[a]) > mean(compared[b]);
    });
    for (std::size_t i : order) {
      c.rows.push_back(compared[i]);
      if (fr.k) c.mean_rank.push_back(fr.mean_rank[i]);
      c.compared.push_back(c.rows.size() - 1);
    }
    std::stable_sort(left.begin(), left.end(), [&](const auto& a, const auto& b) { return mean(a) > mean(b); });
    for (const auto& e : left) {
      c.rows.push_back(e);
      c.left_out.push_back(fmt::format("{}: {} of {} jobs", e, by_est.at(e).size(), most));
    }
    c.blocks = fr.k ? fr.n : 0;
    if (fr.k) {
      c.chi2 = fr.chi2;
      c.iman_davenport = fr.iman_davenport;
      c.df1 = fr.df1;
      c.df2 = fr.df2;
      c.p = fr.p;
      c.critical_difference = NemenyiCriticalDifference(fr.k, fr.n);
    }
    const std::size_t k = c.rows.size();
    c.win.assign(k, std::vector<WinCell>(k));
    for (std::size_t i = 0; i < k; ++i) {
      c.mean_score.push_back(mean(c.rows[i]));
      c.jobs.push_back(by_est.at(c.rows[i]).size());
      for (std::size_t j = 0; j < k; ++j) {
        if (i == j) continue;
        WinCell& w = c.win[i][j];
        for (const auto& [b, v] : by_est.at(c.rows[i])) {
          const auto it = by_est.at(c.rows[j]).find(b);
          if (it == by_est.at(c.rows[j]).end()) continue;
          ++w.n;
          if (std::abs(v - it->second) <= kTie) ++w.ties;
          else if (v > it->second) ++w.wins;
        }
      }
    }
    // Against the control: the one named, else the best row by mean rank.
    if (!control.empty()) {
      if (std::find(c.rows.begin(), c.rows.end(), control) != c.rows.end()) c.control = control;
    } else if (!c.rows.empty()) {
      c.control = c.rows[0];
    }
    if (!c.control.empty()) {
      const auto& ctl = by_est.at(c.control);
      std::vector<double> p;
      for (const auto& e : c.rows) {
        if (e == c.control) continue;
        ControlTest t;
        t.row = e;
        std::vector<double> d;
        for (const auto& [b, v] : by_est.at(e)) {
          const auto it = ctl.find(b);
          if (it == ctl.end()) continue;
          d.push_back(v - it->second);
          ++t.n;
          if (std::abs(d.back()) <= kTie) ++t.ties;
          else if (d.back() > 0) ++t.wins;
          else ++t.losses;
        }
        t.mean_difference = d.empty() ? NAN : std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
        t.p = WilcoxonSignedRankP(d, kTie);
        p.push_back(t.p);
        c.against_control.push_back(t);
      }
      const auto adj = HolmAdjust(p);
      for (std::size_t i = 0; i < adj.size(); ++i) c.against_control[i].p_holm = adj[i];
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

std::string Num(double v, const char* spec = "{:.2f}") { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "-"; }
std::string P(double p) { return std::isfinite(p) ? (p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p)) : "-"; }

// Groups of the critical-difference diagram: maximal runs of consecutive
// rows (by mean rank) whose ranks lie within the CD of each other.
std::vector<std::pair<std::size_t, std::size_t>> CdGroups(const std::vector<double>& rank, double cd) {
  std::vector<std::pair<std::size_t, std::size_t>> g;
  std::size_t last_end = 0;
  for (std::size_t i = 0; i < rank.size(); ++i) {
    std::size_t j = i;
    while (j + 1 < rank.size() && rank[j + 1] - rank[i] < cd) ++j;
    if (j > i && (g.empty() || j > last_end)) {
      g.push_back({i, j});
      last_end = j;
    }
  }
  return g;
}

}  // namespace

std::string CompareMarkdown(const std::vector<ForceComparison>& all, const std::string& source) {
  std::string md = fmt::format("# Comparison of the rows of `{}`\n\n", MdCell(source));
  md += "Per force source (docs/metrics.md, \"Comparing rows\"): the Friedman test over the jobs (dataset x instance x wheel) every "
        "compared row ran, with the Iman-Davenport F; the Nemenyi critical difference (CD) of the mean ranks at alpha 0.05 (rows "
        "further apart than the CD differ); Wilcoxon signed-rank tests of each row against the control on their common jobs, "
        "Holm-corrected over the force source's tests; and the win-rate matrix: the share of common jobs on which the row's score "
        "beats the column's (ties, within 1e-6 points, count for neither), with n.\n";
  for (const auto& c : all) {
    md += fmt::format("\n## Force source `{}`\n\n", MdCell(c.force));
    if (c.blocks)
      md += fmt::format("Friedman over {} rows and {} jobs: chi^2 = {:.2f}, Iman-Davenport F = {:.2f} on ({:g}, {:g}) degrees of freedom, p = {}; "
                        "critical difference {:.3f}.\n\n",
                        c.compared.size(), c.blocks, c.chi2, c.iman_davenport, c.df1, c.df2, P(c.p), c.critical_difference);
    else
      md += "Friedman: not computed (fewer than 2 rows or 2 common jobs).\n\n";
    if (!c.left_out.empty()) {
      md += "Left out of the Friedman test (fewer jobs than the others): ";
      for (std::size_t i = 0; i < c.left_out.size(); ++i) md += (i ? "; " : "") + MdCell(c.left_out[i]);
      md += ".\n\n";
    }
    md += fmt::format("Control: `{}`.\n\n", MdCell(c.control.empty() ? "-" : c.control));
    md += "| row | mean rank | jobs | mean score | vs control: wins / ties / losses (n) | mean difference | p | Holm p |\n|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < c.rows.size(); ++i) {
      std::string vs = "(control)", diff = "-", p = "-", ph = "-";
      for (const auto& t : c.against_control)
        if (t.row == c.rows[i]) {
          vs = fmt::format("{} / {} / {} ({})", t.wins, t.ties, t.losses, t.n);
          diff = Num(t.mean_difference);
          p = P(t.p);
          ph = P(t.p_holm) + (t.p_holm < 0.05 ? " *" : "");
        }
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", MdCell(c.rows[i]), i < c.mean_rank.size() ? Num(c.mean_rank[i], "{:.3f}") : "-",
                        c.jobs[i], Num(c.mean_score[i]), vs, diff, p, ph);
    }
    md += "\nWin rate (row beats column, share of common jobs, n):\n\n| |";
    for (const auto& r : c.rows) md += fmt::format(" {} |", MdCell(r));
    md += "\n|---|";
    for (std::size_t i = 0; i < c.rows.size(); ++i) md += "---|";
    md += "\n";
    for (std::size_t i = 0; i < c.rows.size(); ++i) {
      md += fmt::format("| {} |", MdCell(c.rows[i]));
      for (std::size_t j = 0; j < c.rows.size(); ++j)
        md += i == j ? " - |" : fmt::format(" {} ({}) |", Num(c.win[i][j].share()), c.win[i][j].n);
      md += "\n";
    }
  }
  return md;
}

std::string WinRateCsv(const std::vector<ForceComparison>& all) {
  std::string csv = "force,row,column,wins,ties,n,win_rate\n";
  for (const auto& c : all)
    for (std::size_t i = 0; i < c.rows.size(); ++i)
      for (std::size_t j = 0; j < c.rows.size(); ++j) {
        if (i == j) continue;
        const WinCell& w = c.win[i][j];
        csv += fmt::format("{},{},{},{},{},{},{}\n", CsvField(c.force), CsvField(c.rows[i]), CsvField(c.rows[j]), w.wins, w.ties, w.n,
                           w.n ? fmt::format("{:.6f}", w.share()) : "");
      }
  return csv;
}

std::string WinRateSvg(const std::vector<ForceComparison>& all) {
  constexpr double cell = 42, label = 170, top = 150, gap = 40;
  double width = 0, height = 10;
  for (const auto& c : all) {
    width = std::max(width, label + cell * static_cast<double>(c.rows.size()) + 90);
    height += top + cell * static_cast<double>(c.rows.size()) + gap;
  }
  std::string body;
  double y0 = 10;
  for (const auto& c : all) {
    const std::size_t k = c.rows.size();
    body += fmt::format("<text x=\"10\" y=\"{:.0f}\" font-size=\"14\" font-weight=\"bold\">force source {}: % of common jobs the row beats the column (n jobs, t ties)</text>\n",
                        y0 + 16, Xml(c.force));
    for (std::size_t j = 0; j < k; ++j) {
      const double x = label + cell * (static_cast<double>(j) + 0.5);
      body += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" transform=\"rotate(-60 {:.1f} {:.1f})\">{}</text>\n", x, y0 + top - 6, x,
                          y0 + top - 6, Xml(c.rows[j]));
    }
    for (std::size_t i = 0; i < k; ++i) {
      const double y = y0 + top + cell * static_cast<double>(i);
      body += fmt::format("<text x=\"{:.0f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">{}</text>\n", label - 6, y + cell / 2 + 4, Xml(c.rows[i]));
      for (std::size_t j = 0; j < k; ++j) {
        const double x = label + cell * static_cast<double>(j);
        const WinCell& w = c.win[i][j];
        std::string fill = "#dddddd", ink = "#000000", ink2 = "#444444";
        if (i != j && w.n) {
          // Red (0) through white (0.5) to blue (1), ties counted half (two
          // rows with the same answers are white, not red).
          const double s = (static_cast<double>(w.wins) + 0.5 * static_cast<double>(w.ties)) / static_cast<double>(w.n);
          const double t = std::abs(s - 0.5) * 2;
          const int r = static_cast<int>(std::lround(247 + t * ((s < 0.5 ? 178 : 33) - 247)));
          const int g = static_cast<int>(std::lround(247 + t * ((s < 0.5 ? 24 : 102) - 247)));
          const int b = static_cast<int>(std::lround(247 + t * ((s < 0.5 ? 43 : 172) - 247)));
          fill = fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
          if (t > 0.55) ink = ink2 = "#ffffff";  // light text on the dark ends
        }
        body += fmt::format("<rect x=\"{:.0f}\" y=\"{:.0f}\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"{}\" stroke=\"#ffffff\"><title>{} beats {} on {} of {} common jobs ({} ties)</title></rect>\n",
                            x, y, cell, cell, fill, Xml(c.rows[i]), Xml(c.rows[j]), w.wins, w.n, w.ties);
        if (i != j && w.n)
          body += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\" fill=\"{}\">{:.0f}</text>"
                              "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"8\" text-anchor=\"middle\" fill=\"{}\">n {}{}</text>\n",
                              x + cell / 2, y + cell / 2, ink, 100 * w.share(), x + cell / 2, y + cell / 2 + 11, ink2, w.n,
                              w.ties ? fmt::format(" t {}", w.ties) : "");
      }
    }
    y0 += top + cell * static_cast<double>(k) + gap;
  }
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\">\n"
                     "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n{}</svg>\n",
                     width, height, body);
}

std::string CriticalDifferenceSvg(const std::vector<ForceComparison>& all) {
  constexpr double width = 760, left = 190, right = 190, axis_gap = 60;
  std::string body;
  double y0 = 10;
  for (const auto& c : all) {
    const std::size_t k = c.mean_rank.size();
    body += fmt::format("<text x=\"10\" y=\"{:.0f}\" font-size=\"14\" font-weight=\"bold\">force source {}: mean rank over {} jobs (1 = best)</text>\n", y0 + 16,
                        Xml(c.force), c.blocks);
    if (k < 2) {
      body += fmt::format("<text x=\"10\" y=\"{:.0f}\" font-size=\"12\">fewer than 2 rows ran the same jobs: no diagram</text>\n", y0 + 36);
      y0 += 60;
      continue;
    }
    const double x0 = left, x1 = width - right, ya = y0 + axis_gap;
    auto X = [&](double r) { return x0 + (r - 1.0) / static_cast<double>(k - 1) * (x1 - x0); };
    // The critical difference above the axis.
    body += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000000\" stroke-width=\"2\"/>"
                        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\">CD {:.3f}</text>\n",
                        X(1), ya - 28, X(1 + c.critical_difference), ya - 28, X(1), ya - 34, c.critical_difference);
    body += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000000\"/>\n", x0, ya, x1, ya);
    for (std::size_t r = 1; r <= k; ++r)
      body += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000000\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
                          "font-size=\"10\" text-anchor=\"middle\">{4}</text>\n",
                          X(static_cast<double>(r)), ya - 5, ya, ya - 8, r);
    // Rows: the better half labelled on the left, the rest on the right.
    const std::size_t half = (k + 1) / 2;
    const auto groups = CdGroups(c.mean_rank, c.critical_difference);
    const double rows_top = ya + 14 + 8 * static_cast<double>(groups.size());
    for (std::size_t i = 0; i < k; ++i) {
      const bool on_left = i < half;
      const double yl = rows_top + 16 * static_cast<double>(on_left ? i : k - 1 - i);
      const double x = X(c.mean_rank[i]);
      const double xe = on_left ? x0 - 10 : x1 + 10;
      body += fmt::format("<polyline points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"none\" stroke=\"#555555\"/>"
                          "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"{}\">{} ({:.2f})</text>\n",
                          x, ya, x, yl, xe, yl, on_left ? xe - 4 : xe + 4, yl + 4, on_left ? "end" : "start", Xml(c.rows[c.compared[i]]), c.mean_rank[i]);
    }
    // Rows no Nemenyi test separates, joined by a thick bar under the axis.
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const double yb = ya + 10 + 8 * static_cast<double>(g);
      body += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#d62728\" stroke-width=\"4\"/>\n",
                          X(c.mean_rank[groups[g].first]) - 3, yb, X(c.mean_rank[groups[g].second]) + 3, yb);
    }
    y0 = rows_top + 16 * static_cast<double>(half) + 30;
  }
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\">\n"
                     "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n{}</svg>\n",
                     width, y0 + 10, body);
}

SplitGap CompareSplits(const J& dev, const J& test, const std::string& dev_name, const std::string& test_name) {
  auto prov = [](const J& r, const char* k, const char* dflt) {
    return r.contains("provenance") && r["provenance"].is_object() && r["provenance"].contains(k) && r["provenance"][k].is_string()
               ? r["provenance"][k].get<std::string>()
               : std::string(dflt);
  };
  auto split = [&](const J& r) { return prov(r, "split", "dev"); };
  if (split(dev) != "dev") throw InputError(fmt::format("{}: --dev expects a dev-split run, found split '{}'", dev_name, split(dev)));
  if (split(test) != "test") throw InputError(fmt::format("{}: --test expects a run with --split test, found split '{}'", test_name, split(test)));
  if (StringAt(dev, "suite", "") != StringAt(test, "suite", ""))
    throw InputError(fmt::format("{}: suite '{}' is not the dev run's '{}'", test_name, StringAt(test, "suite", ""), StringAt(dev, "suite", "")));
  const auto d = Rank(dev), t = Rank(test);
  SplitGap out;
  std::string md = fmt::format("# Dev-test gap: suite `{}`\n\nDev: `{}`; test: `{}` (split seed hash {}). Gap = dev score - test score; its "
                               "half width combines the two rows' 95 % bootstrap half widths; flagged (`!`) when the gap exceeds both {:g} "
                               "points and that half width (docs/metrics.md, \"Held-out split\").\n\n",
                               MdCell(StringAt(dev, "suite", "")), MdCell(dev_name), MdCell(test_name),
                               MdCell(prov(test, "split_seed_hash", "?")), kSplitGapPoints);
  md += "| estimator | forces | dev n | dev score [95 % CI] | test n | test score [95 % CI] | gap +- half width | flag |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : d) {
    const RankRow* o = nullptr;
    for (const auto& x : t)
      if (x.estimator == r.estimator && x.force == r.force) o = &x;
    if (!o || !r.score.value() || !o->score.value()) continue;
    ++out.rows;
    const double gap = *r.score.value() - *o->score.value();
    const double hd = (r.score_ci95.second - r.score_ci95.first) / 2, ht = (o->score_ci95.second - o->score_ci95.first) / 2;
    const double hw = std::sqrt((std::isfinite(hd) ? hd * hd : 0.0) + (std::isfinite(ht) ? ht * ht : 0.0));
    const bool flag = gap > kSplitGapPoints && gap > hw;
    if (flag) out.flagged.push_back(r.estimator + " on " + r.force);
    md += fmt::format("| {} | {} | {} | {:.1f} [{:.1f}, {:.1f}] | {} | {:.1f} [{:.1f}, {:.1f}] | {:+.1f} +- {:.1f} | {} |\n", MdCell(r.estimator), MdCell(r.force),
                      r.n_jobs, *r.score.value(), r.score_ci95.first, r.score_ci95.second, o->n_jobs, *o->score.value(), o->score_ci95.first,
                      o->score_ci95.second, gap, hw, flag ? "!" : "");
  }
  md += fmt::format("\n{} rows in both runs; {} flagged.\n", out.rows, out.flagged.size());
  out.markdown = md;
  return out;
}

}  // namespace mubench
