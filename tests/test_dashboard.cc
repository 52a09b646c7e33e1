// The HTML dashboard (benchmarks/harness/dashboard.h): every label escaped,
// one leaderboard row per job, the cap on inlined plots, trends from a
// history, nothing fetched from the network.
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "benchmarks/harness/dashboard.h"
#include "benchmarks/harness/history.h"
#include "core/dataset_io.h"
#include "test_util.h"

namespace mubench {
namespace {

using J = nlohmann::ordered_json;
using testing::TempDir;

J PaperResults(std::size_t jobs) {
  static const J full = ParseJson(testing::ReadText(std::string(MUBENCH_TEST_DATA) + "/../../results/paper/results.json"), "paper");
  J r = full;
  J cut = J::array();
  for (std::size_t i = 0; i < jobs && i < full["jobs"].size(); ++i) cut.push_back(full["jobs"][i]);
  r["jobs"] = cut;
  return r;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

const std::vector<std::string> kHostile = {"<script>alert(1)</script>", "a,b", "../x", "q\"uo'te", "fish & chips"};

J HostileResults() {
  J r = PaperResults(6);
  for (std::size_t i = 0; i < kHostile.size(); ++i) {
    r["jobs"][i]["estimator"] = kHostile[i];
    r["jobs"][i]["dataset"] = kHostile[(i + 1) % kHostile.size()];
    r["jobs"][i]["force"] = kHostile[(i + 2) % kHostile.size()];
  }
  r["jobs"][5]["segments"][0]["road"] = "<script>alert(2)</script>";
  r["suite"] = "<b>suite</b>";
  r["not_run"] = J::array({J{{"estimator", "<script>alert(3)</script>"}, {"force", "a,b"}, {"dataset", "../x"}, {"wheel", "fl"},
                             {"not_run", "needs q\"uo'te"}}});
  return r;
}

TEST(Dashboard, EveryLabelIsEscaped) {
  const Dashboard d = BuildDashboard(HostileResults(), nullptr, {}, 2);
  EXPECT_EQ(Count(d.html, "<script"), 1u) << "only the page's own inline script";
  EXPECT_EQ(d.html.find("alert(1)</script>"), std::string::npos);
  EXPECT_EQ(d.html.find("<b>suite"), std::string::npos);
  EXPECT_NE(d.html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(d.html.find("&lt;script&gt;alert(2)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(d.html.find("&lt;script&gt;alert(3)&lt;/script&gt;"), std::string::npos);  // a job that did not run
  EXPECT_NE(d.html.find("q&quot;uo&apos;te"), std::string::npos);
  EXPECT_NE(d.html.find("fish &amp; chips"), std::string::npos);
  EXPECT_EQ(d.html.find("fish & chips"), std::string::npos);
  EXPECT_EQ(d.html.find("q\"uo"), std::string::npos);
  // Attribute values never break out of their quotes.
  EXPECT_EQ(d.html.find("'te"), std::string::npos);
  // Linked plots: one safe file name each, inside plots/.
  ASSERT_EQ(d.files.size(), 4u);
  for (const auto& [path, svg] : d.files) {
    EXPECT_EQ(path.rfind("plots/", 0), 0u) << path;
    const std::string leaf = path.substr(6);
    EXPECT_EQ(leaf.find('/'), std::string::npos) << path;
    EXPECT_EQ(leaf.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.-_"), std::string::npos) << path;
    EXPECT_EQ(svg.find("<script"), std::string::npos);
  }
}

TEST(Dashboard, OneLeaderboardRowPerJobAndSegment) {
  const J r = PaperResults(1000);  // every job of the committed paper run, the vehicle-level (sensors) ones too
  const Dashboard d = BuildDashboard(r, nullptr, {});
  EXPECT_EQ(d.rows, r["jobs"].size());
  EXPECT_EQ(Count(d.html, "<tr id='job-"), r["jobs"].size());
  std::size_t segments = 0;
  for (const auto& j : r["jobs"]) segments += j["segments"].size();
  const auto seg_table = d.html.substr(d.html.find("<table id='segments'"));
  EXPECT_EQ(Count(seg_table.substr(0, seg_table.find("</table>")), "<tr data-roads="), segments);
  // Filters for every road, force source and wheel of the run.
  for (const char* v : {"value='dry'", "value='ice'", "value='ukf'", "value='sensors'", "value='fl'"}) EXPECT_NE(d.html.find(v), std::string::npos) << v;
  for (const char* id : {"filter-roads", "filter-forces", "filter-wheels"}) EXPECT_NE(d.html.find(id), std::string::npos);
}

TEST(Dashboard, JobsThatDidNotRunAreListedWithTheirReason) {
  J r = PaperResults(6);
  EXPECT_EQ(BuildDashboard(r, nullptr, {}).html.find("id='not-run'"), std::string::npos);  // none: no table
  r["not_run"] = J::array({J{{"estimator", "trail"}, {"force", "ekf"}, {"dataset", "chicane-dugoff"}, {"wheel", "fl"},
                             {"not_run", "needs the tire's aligning moment"}},
                           J{{"estimator", "slip_slope"}, {"force", "ekf"}, {"dataset", "chicane-mf"}, {"wheel", "fl"},
                             {"not_run", "needs the slip ratio"}}});
  const Dashboard d = BuildDashboard(r, nullptr, {});
  const auto table = d.html.substr(d.html.find("id='not-run'"));
  EXPECT_NE(d.html.find("<h2>Not run (2 jobs)</h2>"), std::string::npos);
  EXPECT_EQ(Count(table.substr(0, table.find("</table>")), "<tr data-forces="), 2u);
  EXPECT_NE(table.find("<td>needs the slip ratio</td>"), std::string::npos);
  EXPECT_EQ(d.rows, 6u);  // the leaderboard's rows are the jobs that ran
}

TEST(Dashboard, PlotsBeyondTheCapAreLinkedFiles) {
  const J r = PaperResults(46);
  const Dashboard all = BuildDashboard(r, nullptr, {});
  EXPECT_EQ(all.inline_plots, 46u);
  EXPECT_EQ(all.linked_plots, 0u);
  EXPECT_EQ(Count(all.html, "<svg"), 46u);
  const Dashboard capped = BuildDashboard(r, nullptr, {}, 10);
  EXPECT_EQ(capped.inline_plots, 10u);
  EXPECT_EQ(capped.linked_plots, 36u);
  EXPECT_EQ(capped.files.size(), 36u);
  EXPECT_EQ(Count(capped.html, "<svg"), 10u);
  for (const auto& [path, svg] : capped.files) EXPECT_NE(capped.html.find(fmt::format("href='{}'", path)), std::string::npos) << path;
  EXPECT_LT(capped.html.size(), all.html.size());
}

TEST(Dashboard, NothingComesFromTheNetwork) {
  const Dashboard d = BuildDashboard(PaperResults(46), nullptr, {});
  std::string page = d.html;
  const std::string ns = "http://www.w3.org/2000/svg";  // a name, never fetched
  for (auto p = page.find(ns); p != std::string::npos; p = page.find(ns)) page.erase(p, ns.size());
  EXPECT_EQ(page.find("http:"), std::string::npos);
  EXPECT_EQ(page.find("https:"), std::string::npos);
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@import"), std::string::npos);
}

TEST(Dashboard, TrendsFromTheHistory) {
  TempDir dir;
  HistoryDb db(dir / "h.sqlite", HistoryDb::Mode::kCreate);
  J r = PaperResults(6);
  for (int c = 0; c < 3; ++c) {
    r["provenance"]["git_commit"] = fmt::format("e{:011d}", c);
    r["provenance"]["git_commit_date"] = fmt::format("2026-01-0{}T00:00:00+00:00", c + 1);
    db.Add(r, "x");
  }
  std::set<std::string> estimators;
  for (const auto& j : r["jobs"]) estimators.insert(j["estimator"].get<std::string>());
  const Dashboard d = BuildDashboard(r, &db, {});
  EXPECT_EQ(d.trend_charts, estimators.size());
  EXPECT_EQ(Count(d.html, "<svg"), 6u + estimators.size());
  EXPECT_NE(d.html.find("3 runs of suite"), std::string::npos);
  EXPECT_NE(d.html.find("e0000000000"), std::string::npos);  // commits on the axis
  const Dashboard none = BuildDashboard(r, nullptr, {});
  EXPECT_EQ(none.trend_charts, 0u);
}

TEST(Dashboard, WrittenThroughTheOutputHelperWithAMarker) {
  TempDir dir;
  const J r = PaperResults(5);
  const Dashboard d = BuildDashboard(r, nullptr, {}, 3);
  {
    OutputFolder out(dir / "dash", false);
    WriteDashboard(d, out);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "dash/index.html"));
  EXPECT_TRUE(std::filesystem::exists(dir / "dash/.mubench-results"));
  EXPECT_EQ(testing::ReadText(dir / "dash/index.html"), d.html);
  for (const auto& [path, svg] : d.files) EXPECT_EQ(testing::ReadText(dir / fmt::format("dash/{}", path)), svg);
  // A folder mubench did not write is refused.
  std::filesystem::create_directories(dir / "mine");
  testing::WriteText(dir / "mine/notes.txt", "mine");
  EXPECT_ANY_THROW(OutputFolder(dir / "mine", false));
}

}  // namespace
}  // namespace mubench
