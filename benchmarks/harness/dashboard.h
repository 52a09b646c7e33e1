#pragma once
// The HTML dashboard (docs/history.md): one self-contained static page of a
// run, index.html, with the leaderboard (sortable and filterable by road,
// force source and wheel with a little inline JavaScript; complete and
// readable without it), a mu-vs-time plot per job as inline SVG (up to a
// cap; beyond it written as SVG files beside the page and linked), and,
// given a history, each estimator's score over commits. No network at view
// time: no CDN, fonts or external scripts. Every label is escaped.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/output.h"

namespace mubench {

class HistoryDb;

/// Plots inlined in the page; the rest are linked files (plots/job-*.svg).
inline constexpr std::size_t kDashboardInlinePlots = 60;

struct Dashboard {
  std::string html;                                         ///< index.html
  std::vector<std::pair<std::string, std::string>> files;   ///< (relative path, SVG) of the linked plots
  std::size_t rows = 0, inline_plots = 0, linked_plots = 0, trend_charts = 0;
};

/// The page of a results object (ValidateResults accepted it); `db` (may be
/// null) adds the trends of the results' suite, runs ordered by OrderRuns(topo).
Dashboard BuildDashboard(const nlohmann::ordered_json& results, const HistoryDb* db, const std::vector<std::string>& topo,
                         std::size_t inline_cap = kDashboardInlinePlots);
/// Writes it into `out` (index.html, plots/, the marker) and commits it.
void WriteDashboard(const Dashboard& d, OutputFolder& out);

}  // namespace mubench
